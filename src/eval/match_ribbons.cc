// A model window of k parts matched to k truth windows in a row (a ribbon of
// IfcWindows sharing their jamb bars): see MatchRibbons in measures.h.
#include <algorithm>
#include <cmath>

#include "scan2bim/eval/measures.h"

namespace scan2bim::eval {

namespace {

constexpr double kMaxSinParallel = 0.17;  // members within 10 deg of the window's wall

// A truth window's extent along the predicted window's wall line.
struct Member {
  int t;
  double u0, u1, z0, z1;
};

// The truth windows in `free` on p's wall line (parallel, within
// max_plane_m of its plane), sorted along it, u from p's centre.
std::vector<Member> Candidates(const std::vector<Opening>& truth, const Opening& p,
                               const Eigen::Vector2d& u, const std::vector<int>& free,
                               double max_plane_m) {
  const Eigen::Vector2d n(-u.y(), u.x());
  std::vector<Member> out;
  for (int t : free) {
    const Opening& o = truth[t];
    if (o.axis.norm() > 0 && std::abs(o.axis.normalized().dot(n)) > kMaxSinParallel) continue;
    const Eigen::Vector2d d = o.center.head<2>() - p.center.head<2>();
    if (std::abs(d.dot(n)) > max_plane_m) continue;
    const double c = d.dot(u);
    out.push_back({t, c - o.width / 2, c + o.width / 2, o.center.z() - o.height / 2,
                   o.center.z() + o.height / 2});
  }
  std::sort(out.begin(), out.end(), [](const Member& a, const Member& b) { return a.u0 < b.u0; });
  return out;
}

// Members [i, i + k) as one rectangle when they lie in line and adjacent:
// gaps (or overlaps: a shared bar) of at most max_gap_m, sills and heads
// within max_gap_m of the first's.
bool Union(const std::vector<Member>& m, size_t i, size_t k, double max_gap_m, Member* out) {
  *out = m[i];
  for (size_t j = i + 1; j < i + k; ++j) {
    if (std::abs(m[j].u0 - m[j - 1].u1) > max_gap_m) return false;
    if (std::abs(m[j].z0 - m[i].z0) > max_gap_m || std::abs(m[j].z1 - m[i].z1) > max_gap_m)
      return false;
    out->u1 = std::max(out->u1, m[j].u1);
    out->z0 = std::min(out->z0, m[j].z0);
    out->z1 = std::max(out->z1, m[j].z1);
  }
  return true;
}

// The union as an opening in p's frame (centre on p's wall line).
Opening UnionOpening(const Opening& p, const Eigen::Vector2d& u, const Member& r) {
  Opening o;
  o.center.head<2>() = p.center.head<2>() + 0.5 * (r.u0 + r.u1) * u;
  o.center.z() = 0.5 * (r.z0 + r.z1);
  o.width = r.u1 - r.u0;
  o.height = r.z1 - r.z0;
  o.axis = u;
  return o;
}

// Truth windows p may take: unmatched or matched to p; p's single-match IoU.
std::vector<int> FreeFor(int p, size_t truth_count, const std::vector<OpeningMatch>& matches,
                         double* single_iou) {
  std::vector<char> taken(truth_count, 0);
  *single_iou = 0;
  for (const OpeningMatch& m : matches) {
    if (m.pred == p)
      *single_iou = m.iou;
    else
      taken[m.truth] = 1;
  }
  std::vector<int> free;
  for (size_t t = 0; t < truth_count; ++t)
    if (!taken[t]) free.push_back(static_cast<int>(t));
  return free;
}

}  // namespace

void MatchRibbons(const std::vector<Opening>& truth, const std::vector<Opening>& pred,
                  double min_iou, double max_center_dist_m, double max_gap_m,
                  std::vector<OpeningMatch>* matches) {
  for (size_t p = 0; p < pred.size(); ++p) {
    const Opening& w = pred[p];
    const size_t k = w.parts >= 2 ? static_cast<size_t>(w.parts) : 0;
    if (k == 0 || w.axis.norm() == 0) continue;
    const Eigen::Vector2d u = w.axis.normalized();
    double best_iou = 0;
    const std::vector<Member> m =
        Candidates(truth, w, u, FreeFor(static_cast<int>(p), truth.size(), *matches, &best_iou),
                   max_center_dist_m);
    size_t best = m.size();
    Member best_union{};
    for (size_t i = 0; i + k <= m.size(); ++i) {
      Member r;
      if (!Union(m, i, k, max_gap_m, &r)) continue;
      const Opening o = UnionOpening(w, u, r);
      const double iou = OpeningIoU(o, w);
      if ((o.center - w.center).norm() > max_center_dist_m || iou + 1e-12 < min_iou ||
          iou <= best_iou)
        continue;
      best_iou = iou, best = i, best_union = r;
    }
    if (best == m.size()) continue;  // no ribbon, or its single match fits better
    const Opening o = UnionOpening(w, u, best_union);
    matches->erase(std::remove_if(matches->begin(), matches->end(),
                                  [&](const OpeningMatch& x) { return x.pred == int(p); }),
                   matches->end());
    for (size_t j = best; j < best + k; ++j) {
      OpeningMatch x;
      x.truth = m[j].t;
      x.pred = static_cast<int>(p);
      x.iou = best_iou;
      x.center_distance_m = (o.center - w.center).norm();
      x.width_error_m = w.width - o.width;
      x.height_error_m = w.height - o.height;
      x.ribbon = static_cast<int>(k);
      matches->push_back(x);
    }
  }
}

}  // namespace scan2bim::eval
