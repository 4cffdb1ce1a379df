#include "scan2bim/eval/measures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <tuple>

#include "internal/plan_buckets.h"
#include "scan2bim/core/error.h"

namespace scan2bim::eval {

namespace {

std::optional<double> Ratio(double num, double den) {
  if (den <= 0) return std::nullopt;
  return num / den;
}

constexpr double kPi = 3.14159265358979323846;

}  // namespace

std::optional<double> Median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + n / 2, v.end());
  double hi = v[n / 2];
  if (n % 2) return hi;
  double lo = *std::max_element(v.begin(), v.begin() + n / 2);
  return 0.5 * (lo + hi);
}

std::optional<double> MaxAbs(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// ---------------------------------------------------------------- points

int64_t ConfusionMatrix::total() const {
  return std::accumulate(counts.begin(), counts.end(), int64_t{0});
}

ConfusionMatrix PointConfusion(const std::vector<int32_t>& truth, const std::vector<int32_t>& pred,
                               int num_classes) {
  if (truth.size() != pred.size())
    throw Error("evaluate", "",
                "class labels differ in length: " + std::to_string(truth.size()) + " truth vs " +
                    std::to_string(pred.size()) + " predicted");
  ConfusionMatrix cm;
  cm.num_classes = num_classes;
  cm.counts.assign(static_cast<size_t>(num_classes) * num_classes, 0);
  for (size_t i = 0; i < truth.size(); ++i) {
    int t = truth[i], p = pred[i];
    if (t < 0 || t >= num_classes || p < 0 || p >= num_classes)
      throw Error("evaluate", "",
                  "class value out of range at point " + std::to_string(i) + ": truth " +
                      std::to_string(t) + ", predicted " + std::to_string(p));
    ++cm.counts[static_cast<size_t>(t) * num_classes + p];
  }
  return cm;
}

ClassificationScores ScoreClassification(const ConfusionMatrix& cm) {
  ClassificationScores s;
  s.confusion = cm;
  const int n = cm.num_classes;
  const int64_t total = cm.total();
  int64_t trace = 0;
  double iou_sum = 0;
  for (int c = 0; c < n; ++c) {
    ClassScore k;
    int64_t row = 0, col = 0;
    for (int j = 0; j < n; ++j) {
      row += cm.at(c, j);
      col += cm.at(j, c);
    }
    k.tp = cm.at(c, c);
    k.fn = row - k.tp;
    k.fp = col - k.tp;
    k.tn = total - k.tp - k.fn - k.fp;
    trace += k.tp;
    k.precision = Ratio(k.tp, k.tp + k.fp);
    k.recall = Ratio(k.tp, k.tp + k.fn);
    if (k.precision && k.recall) {
      double sum = *k.precision + *k.recall;
      k.f1 = sum > 0 ? 2 * *k.precision * *k.recall / sum : 0.0;
    } else if (k.present()) {
      k.f1 = 0.0;  // present but one side empty: nothing right
    }
    k.iou = Ratio(k.tp, k.tp + k.fp + k.fn);
    k.specificity = Ratio(k.tn, k.tn + k.fp);
    k.accuracy = Ratio(k.tp + k.tn, total);
    if (k.present()) {
      iou_sum += *k.iou;
      s.mean_iou_classes.push_back(c);
    }
    s.classes.push_back(k);
  }
  s.overall_accuracy = Ratio(trace, total);
  if (!s.mean_iou_classes.empty()) s.mean_iou = iou_sum / s.mean_iou_classes.size();
  return s;
}

// ---------------------------------------------------------------- walls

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
  return std::acos(std::min(1.0, c)) * 180.0 / kPi;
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

}  // namespace

WallScores ScoreWalls(const std::vector<Wall>& truth, const std::vector<Wall>& pred,
                      const WallScoreOptions& opt, const WallObservation* observation) {
  WallScores s;
  s.truth_count = static_cast<int>(truth.size());
  s.pred_count = static_cast<int>(pred.size());
  const bool faces = opt.pred_walls_are_axes;
  std::vector<Sample> ts = SampleWalls(truth, opt.sample_step_m, false);
  std::vector<Sample> ps = SampleWalls(pred, opt.sample_step_m, faces);
  Coverage tc = Cover(truth, ts, pred, faces, opt.buffer_m);
  std::optional<UnlistedWalls> unlisted;
  if (observation && !observation->unlisted_wall_points.empty())
    unlisted.emplace(observation->unlisted_wall_points, 0.25);
  Coverage pc = Cover(pred, ps, truth, false, opt.buffer_m, unlisted ? &*unlisted : nullptr);
  s.on_unlisted_walls_m = pc.on_unlisted_length;
  s.truth_length_m = tc.total_length;
  s.pred_length_m = pc.total_length;
  if (!truth.empty()) s.completeness = Ratio(tc.covered_length, tc.total_length);
  if (!pred.empty()) s.correctness = Ratio(pc.covered_length, pc.total_length);
  if (observation) ScoreObservedLength(truth, ts, tc, opt.buffer_m, *observation, &s);
  bool heights =
      std::all_of(truth.begin(), truth.end(), [](const Wall& w) { return w.HasHeight(); }) &&
      std::all_of(pred.begin(), pred.end(), [](const Wall& w) { return w.HasHeight(); });
  if (heights) {
    if (!truth.empty()) s.completeness_area = Ratio(tc.covered_area, tc.total_area);
    if (!pred.empty()) s.correctness_area = Ratio(pc.covered_area, pc.total_area);
  }
  std::vector<double> within;
  for (double d : tc.distances)
    if (d <= opt.cutoff_m) within.push_back(d);
  s.accuracy_m = Median(within);
  if (!truth.empty()) s.median_distance_m = Median(pc.distances);

  // Candidate pairs: overlap of each truth wall with each predicted wall alone.
  struct Cand {
    double overlap, dist_sum, angle;
    int t, p;
  };
  std::vector<Cand> cands;
  {
    std::map<std::pair<int, int>, std::pair<double, double>> acc;  // overlap, weighted distance
    for (const Sample& smp : ts)
      for (size_t p = 0; p < pred.size(); ++p) {
        double d = WallDistance(smp.pos, pred[p], HalfThickness(pred[p], faces));
        if (d > opt.buffer_m) continue;
        auto& a = acc[{smp.wall, static_cast<int>(p)}];
        a.first += smp.weight;
        a.second += smp.weight * d;
      }
    for (const auto& [key, a] : acc) {
      const Wall& t = truth[key.first];
      const Wall& p = pred[key.second];
      double angle = AngleBetweenDeg(t, p);
      if (angle > opt.match_max_angle_deg) continue;
      if (a.first + 1e-9 < opt.match_min_overlap * std::min(t.Length(), p.Length())) continue;
      cands.push_back({a.first, a.second, angle, key.first, key.second});
    }
  }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
    return std::tie(b.overlap, a.t, a.p) < std::tie(a.overlap, b.t, b.p);
  });
  std::vector<bool> tused(truth.size()), pused(pred.size());
  std::vector<double> len_err, h_err, th_err;
  for (const Cand& c : cands) {
    if (tused[c.t] || pused[c.p]) continue;
    tused[c.t] = pused[c.p] = true;
    const Wall& t = truth[c.t];
    const Wall& p = pred[c.p];
    WallMatch m;
    m.truth = c.t;
    m.pred = c.p;
    m.overlap_m = c.overlap;
    m.angle_deg = c.angle;
    m.mean_distance_m = c.overlap > 0 ? c.dist_sum / c.overlap : 0.0;
    m.length_error_m = p.FaceLength() - t.FaceLength();
    len_err.push_back(m.length_error_m);
    if (t.HasHeight() && p.HasHeight()) {
      m.height_error_m = p.Height() - t.Height();
      h_err.push_back(*m.height_error_m);
    }
    if (t.thickness && p.thickness) {
      m.thickness_error_m = *p.thickness - *t.thickness;
      th_err.push_back(*m.thickness_error_m);
    }
    s.matches.push_back(m);
  }
  std::sort(s.matches.begin(), s.matches.end(),
            [](const WallMatch& a, const WallMatch& b) { return a.truth < b.truth; });
  for (size_t i = 0; i < truth.size(); ++i)
    if (!tused[i]) s.unmatched_truth.push_back(static_cast<int>(i));
  for (size_t i = 0; i < pred.size(); ++i)
    if (!pused[i]) s.unmatched_pred.push_back(static_cast<int>(i));
  auto abs_all = [](std::vector<double> v) {
    for (double& x : v) x = std::abs(x);
    return v;
  };
  s.median_abs_length_error_m = Median(abs_all(len_err));
  s.max_abs_length_error_m = MaxAbs(len_err);
  s.median_abs_height_error_m = Median(abs_all(h_err));
  s.max_abs_height_error_m = MaxAbs(h_err);
  s.median_abs_thickness_error_m = Median(abs_all(th_err));
  s.max_abs_thickness_error_m = MaxAbs(th_err);
  return s;
}

// ---------------------------------------------------------------- openings

double Rect::Area() const { return std::max(0.0, u1 - u0) * std::max(0.0, z1 - z0); }

double RectIoU(const Rect& a, const Rect& b) {
  double w = std::min(a.u1, b.u1) - std::max(a.u0, b.u0);
  double h = std::min(a.z1, b.z1) - std::max(a.z0, b.z0);
  double inter = (w > 0 && h > 0) ? w * h : 0.0;
  double uni = a.Area() + b.Area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

double OpeningIoU(const Opening& truth, const Opening& pred) {
  Eigen::Vector2d axis = truth.axis.norm() > 0 ? truth.axis : pred.axis;
  Eigen::Vector2d delta = pred.center.head<2>() - truth.center.head<2>();
  double du = axis.norm() > 0 ? delta.dot(axis.normalized()) : delta.norm();
  Rect a{-truth.width / 2, truth.width / 2, truth.center.z() - truth.height / 2,
         truth.center.z() + truth.height / 2};
  Rect b{du - pred.width / 2, du + pred.width / 2, pred.center.z() - pred.height / 2,
         pred.center.z() + pred.height / 2};
  return RectIoU(a, b);
}

OpeningScores MatchOpenings(const std::vector<Opening>& truth, const std::vector<Opening>& pred,
                            double min_iou, double max_center_dist_m) {
  OpeningScores s;
  s.truth_count = static_cast<int>(truth.size());
  s.pred_count = static_cast<int>(pred.size());
  struct Cand {
    double iou, dist;
    int t, p;
  };
  std::vector<Cand> cands;
  for (size_t t = 0; t < truth.size(); ++t)
    for (size_t p = 0; p < pred.size(); ++p) {
      double dist = (truth[t].center - pred[p].center).norm();
      if (dist > max_center_dist_m) continue;
      double iou = OpeningIoU(truth[t], pred[p]);
      if (iou + 1e-12 < min_iou || iou <= 0) continue;
      cands.push_back({iou, dist, static_cast<int>(t), static_cast<int>(p)});
    }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
    if (a.iou != b.iou) return a.iou > b.iou;
    if (a.dist != b.dist) return a.dist < b.dist;
    return std::tie(a.t, a.p) < std::tie(b.t, b.p);
  });
  std::vector<bool> tused(truth.size()), pused(pred.size());
  std::vector<double> werr, herr, ious;
  for (const Cand& c : cands) {
    if (tused[c.t] || pused[c.p]) continue;
    tused[c.t] = pused[c.p] = true;
    OpeningMatch m;
    m.truth = c.t;
    m.pred = c.p;
    m.iou = c.iou;
    m.center_distance_m = c.dist;
    m.width_error_m = pred[c.p].width - truth[c.t].width;
    m.height_error_m = pred[c.p].height - truth[c.t].height;
    werr.push_back(std::abs(m.width_error_m));
    herr.push_back(std::abs(m.height_error_m));
    ious.push_back(m.iou);
    s.matches.push_back(m);
  }
  std::sort(s.matches.begin(), s.matches.end(),
            [](const OpeningMatch& a, const OpeningMatch& b) { return a.truth < b.truth; });
  for (size_t i = 0; i < truth.size(); ++i)
    if (!tused[i]) s.missed.push_back(static_cast<int>(i));
  for (size_t i = 0; i < pred.size(); ++i)
    if (!pused[i]) s.false_positives.push_back(static_cast<int>(i));
  s.tp = static_cast<int>(s.matches.size());
  s.fp = static_cast<int>(s.false_positives.size());
  s.fn = static_cast<int>(s.missed.size());
  s.precision = Ratio(s.tp, s.tp + s.fp);
  s.recall = Ratio(s.tp, s.tp + s.fn);
  if (s.precision && s.recall) {
    double sum = *s.precision + *s.recall;
    s.f1 = sum > 0 ? 2 * *s.precision * *s.recall / sum : 0.0;
  } else if (s.tp + s.fp + s.fn > 0) {
    s.f1 = 0.0;
  }
  s.median_abs_width_error_m = Median(werr);
  s.max_abs_width_error_m = MaxAbs(werr);
  s.median_abs_height_error_m = Median(herr);
  s.max_abs_height_error_m = MaxAbs(herr);
  if (!ious.empty()) s.mean_iou = std::accumulate(ious.begin(), ious.end(), 0.0) / ious.size();
  return s;
}

// ---------------------------------------------------------------- rooms

RoomScores ScoreRooms(const std::vector<int32_t>& truth_room, const std::vector<int32_t>& pred_room,
                      double found_min_share) {
  if (truth_room.size() != pred_room.size())
    throw Error("evaluate", "",
                "room labels differ in length: " + std::to_string(truth_room.size()) +
                    " truth vs " + std::to_string(pred_room.size()) + " predicted");
  RoomScores s;
  for (int32_t t : truth_room)
    if (t >= 0) s.truth_ids.push_back(t);
  for (int32_t p : pred_room)
    if (p >= 0) s.pred_ids.push_back(p);
  for (auto* v : {&s.truth_ids, &s.pred_ids}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  const size_t nt = s.truth_ids.size(), np = s.pred_ids.size();
  auto index_of = [](const std::vector<int32_t>& ids, int32_t v) {
    return static_cast<size_t>(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin());
  };
  s.counts.assign(nt, std::vector<int64_t>(np + 1, 0));
  for (size_t i = 0; i < truth_room.size(); ++i) {
    if (truth_room[i] < 0) continue;
    size_t t = index_of(s.truth_ids, truth_room[i]);
    size_t p = pred_room[i] >= 0 ? index_of(s.pred_ids, pred_room[i]) : np;
    ++s.counts[t][p];
  }
  s.row_totals.assign(nt, 0);
  for (size_t t = 0; t < nt; ++t)
    s.row_totals[t] = std::accumulate(s.counts[t].begin(), s.counts[t].end(), int64_t{0});

  s.pred_majority.assign(np, -1);
  for (size_t p = 0; p < np; ++p) {
    int64_t best = 0;
    for (size_t t = 0; t < nt; ++t)
      if (s.counts[t][p] > best) {
        best = s.counts[t][p];
        s.pred_majority[p] = static_cast<int>(t);
      }
  }
  s.primary.assign(nt, -1);
  for (size_t p = 0; p < np; ++p) {
    int t = s.pred_majority[p];
    if (t < 0) continue;
    int& cur = s.primary[t];
    if (cur < 0 || s.counts[t][p] > s.counts[t][cur]) cur = static_cast<int>(p);
  }
  std::vector<int> column_of(np, -1);  // room column, or -1 for over-segmentation
  for (size_t t = 0; t < nt; ++t)
    if (s.primary[t] >= 0) column_of[s.primary[t]] = static_cast<int>(t);

  int64_t total = 0, correct = 0, majority = 0, over = 0, unlabelled = 0;
  s.matrix.assign(nt, std::vector<double>(nt + 2, 0.0));
  s.found.assign(nt, false);
  for (size_t t = 0; t < nt; ++t) {
    std::vector<int64_t> row(nt + 2, 0);
    for (size_t p = 0; p < np; ++p) {
      int64_t c = s.counts[t][p];
      row[column_of[p] >= 0 ? column_of[p] : nt] += c;
      if (s.pred_majority[p] == static_cast<int>(t)) majority += c;
    }
    row[nt + 1] = s.counts[t][np];
    const int64_t n = s.row_totals[t];
    for (size_t j = 0; j < nt + 2; ++j) s.matrix[t][j] = n > 0 ? double(row[j]) / n : 0.0;
    total += n;
    correct += row[t];
    over += row[nt];
    unlabelled += row[nt + 1];
    if (s.primary[t] >= 0 && n > 0 &&
        double(s.counts[t][s.primary[t]]) >= found_min_share * double(n) - 1e-9) {
      s.found[t] = true;
      ++s.found_count;
    }
  }
  s.correct_share = Ratio(correct, total);
  s.majority_share = Ratio(majority, total);
  s.over_segmentation_share = Ratio(over, total);
  s.unlabelled_share = Ratio(unlabelled, total);
  return s;
}

}  // namespace scan2bim::eval
