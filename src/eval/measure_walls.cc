// Wall measures: ISPRS completeness / correctness along the walls (by their
// faces or axes, in a buffer), accuracy, and a one-to-one matching with each
// match's length, height and thickness errors.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <tuple>

#include "internal/plan_buckets.h"
#include "internal/ratio.h"
#include "scan2bim/core/math.h"
#include "scan2bim/eval/measures.h"

namespace scan2bim::eval {

using internal::Ratio;

double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  Eigen::Vector2d ab = b - a;
  double len2 = ab.squaredNorm();
  double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

namespace {

struct Sample {
  Eigen::Vector2d pos, alt;  // a face position; alt: the opposite face's (pos when one face)
  double weight;             // length represented
  int wall;
};

// Half the thickness of a wall compared by its faces, 0 when compared as a line.
double HalfThickness(const Wall& w, bool faces) {
  return faces && w.thickness && *w.thickness > 0 ? 0.5 * *w.thickness : 0.0;
}

Eigen::Vector2d Perp(const Wall& w) {
  Eigen::Vector2d d = w.end - w.start;
  return d.norm() > 0 ? Eigen::Vector2d(-d.y(), d.x()).normalized() : Eigen::Vector2d::Zero();
}

// Distance from p to the nearer face of w (its line when h == 0).
double WallDistance(const Eigen::Vector2d& p, const Wall& w, double h) {
  if (h <= 0) return PointSegmentDistance(p, w.start, w.end);
  const Eigen::Vector2d o = h * Perp(w);
  return std::min(PointSegmentDistance(p, w.start + o, w.end + o),
                  PointSegmentDistance(p, w.start - o, w.end - o));
}

std::vector<Sample> SampleWalls(const std::vector<Wall>& walls, double step, bool faces) {
  std::vector<Sample> out;
  for (size_t w = 0; w < walls.size(); ++w) {
    double len = walls[w].Length();
    if (!(len > 0)) continue;
    const Eigen::Vector2d o = HalfThickness(walls[w], faces) * Perp(walls[w]);
    int n = std::max(1, static_cast<int>(std::ceil(len / step - 1e-9)));
    for (int i = 0; i < n; ++i) {
      double t = (i + 0.5) / n;
      const Eigen::Vector2d p = walls[w].start + t * (walls[w].end - walls[w].start);
      out.push_back({p + o, p - o, len / n, static_cast<int>(w)});
    }
  }
  return out;
}

// Length of the union of intervals.
double UnionLength(std::vector<std::pair<double, double>> iv) {
  std::sort(iv.begin(), iv.end());
  double total = 0, lo = 0, hi = 0;
  bool open = false;
  for (auto [a, b] : iv) {
    if (b <= a) continue;
    if (!open || a > hi) {
      if (open) total += hi - lo;
      lo = a;
      hi = b;
      open = true;
    } else {
      hi = std::max(hi, b);
    }
  }
  if (open) total += hi - lo;
  return total;
}

// Unlisted truth wall points (WallObservation) in a plan grid.
class UnlistedWalls {
 public:
  UnlistedWalls(const std::vector<Eigen::Vector3d>& points, double cell_m)
      : points_(points), buckets_(points, cell_m, [](size_t) { return true; }) {}
  // The z extent of the points within `across` of the face point p (across
  // the wall direction d) and `along` of it along d; none when fewer than
  // kMinPoints (a stray point is no wall).
  std::optional<std::pair<double, double>> Near(const Eigen::Vector2d& p, const Eigen::Vector2d& d,
                                                double across, double along) const {
    int n = 0;
    double z0 = std::numeric_limits<double>::infinity(), z1 = -z0;
    buckets_.ForNear(p, std::max(across, along), [&](int32_t k) {
      const Eigen::Vector2d q = points_[k].head<2>() - p;
      if (std::abs(q.dot(d)) > along || std::abs(q.x() * d.y() - q.y() * d.x()) > across) return;
      ++n;
      z0 = std::min(z0, points_[k].z());
      z1 = std::max(z1, points_[k].z());
    });
    if (n < kMinPoints) return std::nullopt;
    return std::make_pair(z0, z1);
  }

 private:
  static constexpr int kMinPoints = 3;
  const std::vector<Eigen::Vector3d>& points_;
  internal::PlanBuckets buckets_;
};

// Half the length along a predicted face over which unlisted wall points
// support a sample: coarse scans sample far walls every 20-40 cm.
constexpr double kUnlistedAlongM = 0.25;

struct Coverage {
  double covered_length = 0, total_length = 0;
  double on_unlisted_length = 0;
  double covered_area = 0, total_area = 0;
  std::vector<double> distances;  // per sample, to the nearest other wall
};

// Covers samples of `from` walls by `to` walls (by their faces when to_faces),
// or by unlisted truth wall points when given.
Coverage Cover(const std::vector<Wall>& from, const std::vector<Sample>& samples,
               const std::vector<Wall>& to, bool to_faces, double buffer,
               const UnlistedWalls* unlisted = nullptr) {
  Coverage c;
  std::vector<std::pair<double, double>> iv;
  for (const Sample& s : samples) {
    const Wall& w = from[s.wall];
    double dmin = std::numeric_limits<double>::infinity();
    iv.clear();
    for (const Wall& o : to) {
      const double h = HalfThickness(o, to_faces);
      double d = std::min(WallDistance(s.pos, o, h), WallDistance(s.alt, o, h));
      dmin = std::min(dmin, d);
      if (d <= buffer)
        iv.emplace_back(std::max(w.bottom_z, o.bottom_z), std::min(w.top_z, o.top_z));
    }
    c.distances.push_back(dmin);
    c.total_length += s.weight;
    if (dmin > buffer && unlisted) {
      const Eigen::Vector2d d = (w.end - w.start).normalized();
      auto z = unlisted->Near(s.pos, d, buffer, kUnlistedAlongM);
      if (!z) z = unlisted->Near(s.alt, d, buffer, kUnlistedAlongM);
      if (z) {
        iv.emplace_back(std::max(w.bottom_z, z->first), std::min(w.top_z, z->second));
        c.covered_length += s.weight;
        c.on_unlisted_length += s.weight;
      }
    }
    if (dmin <= buffer) c.covered_length += s.weight;
    c.total_area += s.weight * std::max(0.0, w.Height());
    c.covered_area += s.weight * UnionLength(iv);
  }
  return c;
}

double AngleBetweenDeg(const Wall& a, const Wall& b) {
  Eigen::Vector2d da = a.end - a.start, db = b.end - b.start;
  if (da.norm() <= 0 || db.norm() <= 0) return 0.0;
  double c = std::abs(da.normalized().dot(db.normalized()));
  return Degrees(std::acos(std::min(1.0, c)));
}

// Covered share of the observed truth length (samples in observed pieces).
void ScoreObservedLength(const std::vector<Wall>& truth, const std::vector<Sample>& ts,
                         const Coverage& tc, double buffer, const WallObservation& obs,
                         WallScores* s) {
  double covered = 0;
  for (size_t i = 0; i < ts.size(); ++i) {
    const Wall& w = truth[ts[i].wall];
    if (static_cast<size_t>(ts[i].wall) >= obs.observed.size()) continue;
    const std::vector<char>& bins = obs.observed[ts[i].wall];
    if (bins.empty()) continue;
    const double t = (ts[i].pos - w.start).norm();
    const size_t b = std::min(bins.size() - 1, static_cast<size_t>(t / obs.bin_m));
    if (!bins[b]) continue;
    s->observed_length_m += ts[i].weight;
    if (tc.distances[i] <= buffer) covered += ts[i].weight;
  }
  if (s->observed_length_m > 0) s->completeness_observed = covered / s->observed_length_m;
}

// ISPRS completeness / correctness (by length and, when every wall has a
// height, by area), their distances, and the observed share of the truth.
void ScoreCoverage(const std::vector<Wall>& truth, const std::vector<Sample>& ts,
                   const std::vector<Wall>& pred, const WallScoreOptions& opt,
                   const WallObservation* observation, WallScores* s) {
  const bool faces = opt.pred_walls_are_axes;
  const std::vector<Sample> ps = SampleWalls(pred, opt.sample_step_m, faces);
  const Coverage tc = Cover(truth, ts, pred, faces, opt.buffer_m);
  std::optional<UnlistedWalls> unlisted;
  if (observation && !observation->unlisted_wall_points.empty())
    unlisted.emplace(observation->unlisted_wall_points, 0.25);
  const Coverage pc = Cover(pred, ps, truth, false, opt.buffer_m, unlisted ? &*unlisted : nullptr);
  s->on_unlisted_walls_m = pc.on_unlisted_length;
  s->truth_length_m = tc.total_length;
  s->pred_length_m = pc.total_length;
  if (!truth.empty()) s->completeness = Ratio(tc.covered_length, tc.total_length);
  if (!pred.empty()) s->correctness = Ratio(pc.covered_length, pc.total_length);
  if (observation) ScoreObservedLength(truth, ts, tc, opt.buffer_m, *observation, s);
  const auto has_height = [](const Wall& w) { return w.HasHeight(); };
  if (std::all_of(truth.begin(), truth.end(), has_height) &&
      std::all_of(pred.begin(), pred.end(), has_height)) {
    if (!truth.empty()) s->completeness_area = Ratio(tc.covered_area, tc.total_area);
    if (!pred.empty()) s->correctness_area = Ratio(pc.covered_area, pc.total_area);
  }
  std::vector<double> within;
  for (double d : tc.distances)
    if (d <= opt.cutoff_m) within.push_back(d);
  s->accuracy_m = Median(within);
  if (!truth.empty()) s->median_distance_m = Median(pc.distances);
}

// A truth / predicted wall pair: the truth length the predicted wall alone
// covers, its distance-weighted sum and their angle.
struct PairCandidate {
  double overlap, dist_sum, angle;
  int t, p;
};

// Every pair overlapping enough at a small enough angle, largest overlap first.
std::vector<PairCandidate> CandidatePairs(const std::vector<Wall>& truth,
                                          const std::vector<Sample>& ts,
                                          const std::vector<Wall>& pred,
                                          const WallScoreOptions& opt) {
  const bool faces = opt.pred_walls_are_axes;
  std::map<std::pair<int, int>, std::pair<double, double>> acc;  // overlap, weighted distance
  for (const Sample& smp : ts)
    for (size_t p = 0; p < pred.size(); ++p) {
      const double d = WallDistance(smp.pos, pred[p], HalfThickness(pred[p], faces));
      if (d > opt.buffer_m) continue;
      auto& a = acc[{smp.wall, static_cast<int>(p)}];
      a.first += smp.weight;
      a.second += smp.weight * d;
    }
  std::vector<PairCandidate> cands;
  for (const auto& [key, a] : acc) {
    const Wall& t = truth[key.first];
    const Wall& p = pred[key.second];
    const double angle = AngleBetweenDeg(t, p);
    if (angle > opt.match_max_angle_deg) continue;
    if (a.first + 1e-9 < opt.match_min_overlap * std::min(t.Length(), p.Length())) continue;
    cands.push_back({a.first, a.second, angle, key.first, key.second});
  }
  std::sort(cands.begin(), cands.end(), [](const PairCandidate& a, const PairCandidate& b) {
    return std::tie(b.overlap, a.t, a.p) < std::tie(a.overlap, b.t, b.p);
  });
  return cands;
}

// One match of the pair: its overlap, distance and size errors.
WallMatch MakeMatch(const PairCandidate& c, const Wall& t, const Wall& p) {
  WallMatch m;
  m.truth = c.t;
  m.pred = c.p;
  m.overlap_m = c.overlap;
  m.angle_deg = c.angle;
  m.mean_distance_m = c.overlap > 0 ? c.dist_sum / c.overlap : 0.0;
  m.length_error_m = p.FaceLength() - t.FaceLength();
  if (t.HasHeight() && p.HasHeight()) m.height_error_m = p.Height() - t.Height();
  if (t.thickness && p.thickness) m.thickness_error_m = *p.thickness - *t.thickness;
  return m;
}

// Greedy one-to-one matching (largest overlap first), the unmatched walls of
// both sides, and the median / largest size errors over the matches.
void MatchWalls(const std::vector<Wall>& truth, const std::vector<Wall>& pred,
                const std::vector<PairCandidate>& cands, WallScores* s) {
  std::vector<bool> tused(truth.size()), pused(pred.size());
  std::vector<double> len_err, h_err, th_err;
  for (const PairCandidate& c : cands) {
    if (tused[c.t] || pused[c.p]) continue;
    tused[c.t] = pused[c.p] = true;
    const WallMatch m = MakeMatch(c, truth[c.t], pred[c.p]);
    len_err.push_back(m.length_error_m);
    if (m.height_error_m) h_err.push_back(*m.height_error_m);
    if (m.thickness_error_m) th_err.push_back(*m.thickness_error_m);
    s->matches.push_back(m);
  }
  std::sort(s->matches.begin(), s->matches.end(),
            [](const WallMatch& a, const WallMatch& b) { return a.truth < b.truth; });
  for (size_t i = 0; i < truth.size(); ++i)
    if (!tused[i]) s->unmatched_truth.push_back(static_cast<int>(i));
  for (size_t i = 0; i < pred.size(); ++i)
    if (!pused[i]) s->unmatched_pred.push_back(static_cast<int>(i));
  auto abs_all = [](std::vector<double> v) {
    for (double& x : v) x = std::abs(x);
    return v;
  };
  s->median_abs_length_error_m = Median(abs_all(len_err));
  s->max_abs_length_error_m = MaxAbs(len_err);
  s->median_abs_height_error_m = Median(abs_all(h_err));
  s->max_abs_height_error_m = MaxAbs(h_err);
  s->median_abs_thickness_error_m = Median(abs_all(th_err));
  s->max_abs_thickness_error_m = MaxAbs(th_err);
}

}  // namespace

WallScores ScoreWalls(const std::vector<Wall>& truth, const std::vector<Wall>& pred,
                      const WallScoreOptions& opt, const WallObservation* observation) {
  WallScores s;
  s.truth_count = static_cast<int>(truth.size());
  s.pred_count = static_cast<int>(pred.size());
  const std::vector<Sample> ts = SampleWalls(truth, opt.sample_step_m, false);
  ScoreCoverage(truth, ts, pred, opt, observation, &s);
  MatchWalls(truth, pred, CandidatePairs(truth, ts, pred, opt), &s);
  return s;
}

}  // namespace scan2bim::eval
