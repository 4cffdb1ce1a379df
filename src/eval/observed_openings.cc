// Which truth doors and windows the scan observed: each side of an opening's
// surround on its own host wall, seen or not (see observed.h for the rule).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "internal/plan_buckets.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/eval/observed.h"

namespace scan2bim::eval {

namespace {

using internal::PlanBuckets;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBucketM = 1.0;     // xy buckets of the point index
constexpr double kFloorGapM = 0.05;  // jambs start this far above the sill / threshold
constexpr double kSamePlaneM = 0.1;  // without host faces: openings on one wall plane

bool FrameClass(int32_t c) {
  return c == static_cast<int32_t>(PointClass::kWall) ||
         c == static_cast<int32_t>(PointClass::kDoor) ||
         c == static_cast<int32_t>(PointClass::kWindow);
}

// An opening's frame: u along its wall from its centre, n across, z up.
struct Frame {
  Eigen::Vector2d c, u, n;
  double hw = 0, z0 = 0, z1 = 0;  // half width, bottom, top
  double U(const Eigen::Vector3d& p) const { return (p.head<2>() - c).dot(u); }
  double N(const Eigen::Vector3d& p) const { return (p.head<2>() - c).dot(n); }
};

Frame FrameOf(const Opening& o) {
  Frame f;
  f.c = o.center.head<2>();
  f.u = o.axis.normalized();
  f.n = Eigen::Vector2d(-f.u.y(), f.u.x());
  f.hw = o.width / 2;
  f.z0 = o.center.z() - o.height / 2;
  f.z1 = o.center.z() + o.height / 2;
  return f;
}

bool Shares(const std::vector<int>& a, const std::vector<int>& b) {
  for (int x : a)
    if (std::find(b.begin(), b.end(), x) != b.end()) return true;
  return false;
}

// Where the surround can lie: within the host faces' extent (a corner, the
// floor or the ceiling ends it) and short of the neighbouring openings on
// the same wall (a ribbon's shared jamb bar is no wall to be seen).
struct Limits {
  double u0 = -kInf, u1 = kInf, z0 = -kInf, z1 = kInf;
};

Limits LimitsOf(size_t k, const std::vector<Opening>& openings, const std::vector<Wall>& walls,
                const Frame& f) {
  const Opening& o = openings[k];
  Limits l;
  bool any_face = false;
  for (const Wall& w : walls) {
    if (w.element < 0 ||
        std::find(o.host_faces.begin(), o.host_faces.end(), w.element) == o.host_faces.end())
      continue;
    const double a = (w.start - f.c).dot(f.u), b = (w.end - f.c).dot(f.u);
    l.u0 = any_face ? std::min(l.u0, std::min(a, b)) : std::min(a, b);
    l.u1 = any_face ? std::max(l.u1, std::max(a, b)) : std::max(a, b);
    if (w.HasHeight()) {
      l.z0 = any_face ? std::min(l.z0, w.bottom_z) : w.bottom_z;
      l.z1 = any_face ? std::max(l.z1, w.top_z) : w.top_z;
    }
    any_face = true;
  }
  for (size_t j = 0; j < openings.size(); ++j) {
    const Opening& q = openings[j];
    if (j == k || q.axis.norm() == 0) continue;
    const bool same = !o.host_faces.empty() ? Shares(o.host_faces, q.host_faces)
                                            : std::abs(f.N(q.center)) < kSamePlaneM &&
                                                  std::abs(q.axis.normalized().dot(f.n)) < 0.1;
    if (!same) continue;
    const double qu = f.U(q.center), qw = q.width / 2;
    const double qz0 = q.center.z() - q.height / 2, qz1 = q.center.z() + q.height / 2;
    if (std::min(qz1, f.z1) > std::max(qz0, f.z0)) {  // beside it
      if (qu < 0) l.u0 = std::max(l.u0, qu + qw);
      if (qu > 0) l.u1 = std::min(l.u1, qu - qw);
    } else if (std::min(qu + qw, f.hw) > std::max(qu - qw, -f.hw)) {  // above or below
      if (qz0 >= f.z1) l.z1 = std::min(l.z1, qz0);
      if (qz1 <= f.z0) l.z0 = std::max(l.z0, qz1);
    }
  }
  return l;
}

// One side of the surround: the rectangle [u0, u1] x [z0, z1], its bins
// along z (jambs) or u (head, sill); `outer` is its extent away from the
// opening (the part the limits may cut).
struct Side {
  double u0, u1, z0, z1;
  bool along_z;
  double outer;
};

// The four sides, each reaching band_m into the opening (reveals, frame,
// a closed leaf's edge) and strip_m out of it, clipped to the limits.
std::array<Side, 4> SidesOf(const Frame& f, const Limits& l, const OpeningObservedOptions& o) {
  const double jz0 = f.z0 + kFloorGapM, b = o.band_m, s = o.strip_m;
  Side left{std::max(l.u0, -f.hw - s), -f.hw + b, jz0, f.z1, true, 0};
  left.outer = -f.hw - left.u0;
  Side right{f.hw - b, std::min(l.u1, f.hw + s), jz0, f.z1, true, 0};
  right.outer = right.u1 - f.hw;
  Side head{-f.hw, f.hw, f.z1 - b, std::min(l.z1, f.z1 + s), false, 0};
  head.outer = head.z1 - f.z1;
  Side sill{-f.hw, f.hw, std::max(l.z0, f.z0 - s), f.z0 + b, false, 0};
  sill.outer = f.z0 - sill.z0;
  return {left, right, head, sill};
}

// Share of the side's bins holding min_density_per_m2; -1 when the limits
// leave less than min_present_share of its strip (no surround there).
double Cover(const Side& side, const std::vector<Eigen::Vector3d>& pts, const Frame& f,
             const OpeningObservedOptions& o) {
  if (side.outer < o.min_present_share * o.strip_m) return -1;
  const double len = side.along_z ? side.z1 - side.z0 : side.u1 - side.u0;
  const double across = side.along_z ? side.u1 - side.u0 : side.z1 - side.z0;
  if (!(len > 0) || !(across > 0)) return -1;
  const int bins = std::max(1, static_cast<int>(std::lround(len / o.bin_m)));
  std::vector<int> count(bins, 0);
  for (const Eigen::Vector3d& p : pts) {
    const double u = f.U(p);
    if (u < side.u0 || u > side.u1 || p.z() < side.z0 || p.z() > side.z1) continue;
    const double t = side.along_z ? p.z() - side.z0 : u - side.u0;
    ++count[std::min(bins - 1, static_cast<int>(t / len * bins))];
  }
  const double need = o.min_density_per_m2 * across * len / bins;
  int seen = 0;
  for (int c : count) seen += c >= need;
  return static_cast<double>(seen) / bins;
}

// The surround points of opening k: its host faces' wall points and its own
// (frame, reveals, leaf), or any wall / door / window point without element
// labels; within depth_m of its plane.
std::vector<Eigen::Vector3d> SurroundPoints(const Opening& o, const Frame& f, double reach,
                                            const PlanBuckets& buckets,
                                            const std::vector<Eigen::Vector3d>& points,
                                            const std::vector<int32_t>& cls,
                                            const std::vector<int32_t>& element, double depth_m) {
  const bool by_element = !element.empty() && !o.host_faces.empty();
  std::vector<Eigen::Vector3d> out;
  buckets.ForNear(f.c, reach, [&](int32_t i) {
    const Eigen::Vector3d& p = points[i];
    if (std::abs(f.N(p)) > depth_m) return;
    if (by_element) {
      const int32_t e = element[i];
      const bool own = e >= 0 && e == o.element;
      const bool host =
          static_cast<size_t>(i) < cls.size() &&
          cls[i] == static_cast<int32_t>(PointClass::kWall) &&
          std::find(o.host_faces.begin(), o.host_faces.end(), e) != o.host_faces.end();
      if (!own && !host) return;
    }
    out.push_back(p);
  });
  return out;
}

}  // namespace

void OpeningObservedOptions::Check() const {
  const bool ok = strip_m > 0 && band_m >= 0 && depth_m > 0 && bin_m > 0 &&
                  min_density_per_m2 >= 0 && min_side_cover >= 0 && min_side_cover <= 1 &&
                  min_present_share >= 0 && min_present_share <= 1;
  if (!ok) throw Error("evaluate", "", "opening observation options out of range");
}

bool OpeningObservation::Observed() const {
  if (!known) return true;
  auto seen = [&](int s) { return cover[s] >= min_side_cover; };
  const int jambs_seen = seen(kLeft) + seen(kRight);
  const int jambs_absent = (cover[kLeft] < 0) + (cover[kRight] < 0);
  const int ends_seen = seen(kHead) + seen(kSill);
  // Both jambs give the width; a jamb where the other ends at a corner or a
  // neighbouring opening, with the head or sill; one jamb with both head and
  // sill seen (the other jamb hidden, e.g. behind a curtain or cupboard).
  return jambs_seen == 2 || (jambs_seen + jambs_absent == 2 && ends_seen >= 1) ||
         (jambs_seen == 1 && ends_seen == 2);
}

std::vector<OpeningObservation> ObserveOpenings(const std::vector<Opening>& openings,
                                                const std::vector<Wall>& walls,
                                                const std::vector<Eigen::Vector3d>& points,
                                                const std::vector<int32_t>& truth_class,
                                                const std::vector<int32_t>& truth_element,
                                                const OpeningObservedOptions& options) {
  options.Check();
  static const std::vector<int32_t> kNoElements;
  const std::vector<int32_t>& element =
      truth_element.size() == points.size() ? truth_element : kNoElements;
  const PlanBuckets buckets(points, kBucketM, [&](size_t i) {
    return i >= truth_class.size() || FrameClass(truth_class[i]);
  });
  std::vector<OpeningObservation> out(openings.size());
  for (size_t k = 0; k < openings.size(); ++k) {
    const Opening& o = openings[k];
    out[k].min_side_cover = options.min_side_cover;
    if (o.axis.norm() == 0 || o.width <= 0 || o.height <= 0) continue;
    const Frame f = FrameOf(o);
    const double reach = f.hw + options.strip_m + options.depth_m;
    const std::vector<Eigen::Vector3d> pts =
        SurroundPoints(o, f, reach, buckets, points, truth_class, element, options.depth_m);
    const std::array<Side, 4> sides = SidesOf(f, LimitsOf(k, openings, walls, f), options);
    for (int s = 0; s < 4; ++s) out[k].cover[s] = Cover(sides[s], pts, f, options);
    out[k].known = true;
  }
  return out;
}

void ScoreObserved(const std::vector<OpeningObservation>& observation, OpeningScores* s) {
  std::vector<bool> matched(observation.size(), false);
  for (const OpeningMatch& m : s->matches)
    if (m.truth >= 0 && static_cast<size_t>(m.truth) < matched.size()) matched[m.truth] = true;
  s->observed_count = 0;
  s->tp_observed = 0;
  s->unobserved.clear();
  for (size_t i = 0; i < observation.size(); ++i) {
    if (!observation[i].Observed()) {
      s->unobserved.push_back(static_cast<int>(i));
      continue;
    }
    ++s->observed_count;
    s->tp_observed += matched[i];
  }
  if (s->observed_count > 0)
    s->recall_observed = static_cast<double>(s->tp_observed) / s->observed_count;
  else
    s->recall_observed.reset();
}

}  // namespace scan2bim::eval
