// Predicted openings on truth openings the truth does not list (observed.h).
#include <algorithm>
#include <cmath>

#include "scan2bim/core/point_cloud.h"
#include "scan2bim/eval/observed.h"

namespace scan2bim::eval {
namespace {

// A prediction's box reaches this far either side of its plane: the lining
// and frame of a door or window in the thickest walls (0.5 m) from the
// face the detector put the opening on.
constexpr double kUnlistedDepthM = 0.3;
// The unlisted opening's own points must be at least this share of the truth
// points in the box: a false door beside an unlisted one, reaching its
// lining, does not count.
constexpr double kUnlistedMinShare = 0.25;

}  // namespace

void ScoreOnUnlisted(const std::vector<Opening>& pred, PointClass cls,
                     const std::vector<Eigen::Vector3d>& points,
                     const std::vector<int32_t>& truth_class,
                     const std::vector<int32_t>& truth_element, int min_points, OpeningScores* s) {
  if (min_points <= 0 || truth_class.size() != points.size() ||
      truth_element.size() != points.size())
    return;
  std::vector<int> still;
  for (int k : s->false_positives) {
    const Opening& o = pred[static_cast<size_t>(k)];
    if (o.axis.norm() == 0 || o.width <= 0 || o.height <= 0) {
      still.push_back(k);
      continue;
    }
    const Eigen::Vector2d u = o.axis.normalized(), n(-u.y(), u.x());
    int own = 0, all = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d d = points[i].head<2>() - o.center.head<2>();
      if (std::abs(d.dot(u)) > 0.5 * o.width || std::abs(d.dot(n)) > kUnlistedDepthM ||
          std::abs(points[i].z() - o.center.z()) > 0.5 * o.height)
        continue;
      ++all;
      own += truth_class[i] == static_cast<int32_t>(cls) && truth_element[i] < 0;
    }
    if (own >= min_points && own >= kUnlistedMinShare * all)
      s->on_unlisted.push_back(k);
    else
      still.push_back(k);
  }
  s->false_positives.swap(still);
  SetOpeningRates(s);
}

}  // namespace scan2bim::eval
