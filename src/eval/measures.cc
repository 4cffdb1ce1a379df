// Point, opening and room measures (walls: measure_walls.cc).
#include "scan2bim/eval/measures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <tuple>

#include "internal/ratio.h"
#include "scan2bim/core/error.h"

namespace scan2bim::eval {

using internal::Ratio;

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

void SetOpeningRates(OpeningScores* s) {
  s->tp = static_cast<int>(s->matches.size());
  s->fp = static_cast<int>(s->false_positives.size());
  s->fn = static_cast<int>(s->missed.size());
  // Precision over the predictions (a ribbon's one window is one right
  // prediction), recall over the truth; the same as tp / (tp + fp) one-to-one.
  s->precision = Ratio(s->pred_count - s->fp, s->pred_count);
  s->recall = Ratio(s->tp, s->tp + s->fn);
  s->f1.reset();
  if (s->precision && s->recall) {
    double sum = *s->precision + *s->recall;
    s->f1 = sum > 0 ? 2 * *s->precision * *s->recall / sum : 0.0;
  } else if (s->tp + s->fp + s->fn > 0) {
    s->f1 = 0.0;
  }
}

OpeningScores MatchOpenings(const std::vector<Opening>& truth, const std::vector<Opening>& pred,
                            double min_iou, double max_center_dist_m, double ribbon_max_gap_m) {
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
    s.matches.push_back(m);
  }
  if (ribbon_max_gap_m > 0)
    MatchRibbons(truth, pred, min_iou, max_center_dist_m, ribbon_max_gap_m, &s.matches);
  std::sort(s.matches.begin(), s.matches.end(),
            [](const OpeningMatch& a, const OpeningMatch& b) { return a.truth < b.truth; });
  std::fill(tused.begin(), tused.end(), false);
  std::fill(pused.begin(), pused.end(), false);
  std::vector<double> werr, herr, ious;
  for (const OpeningMatch& m : s.matches) {
    tused[m.truth] = pused[m.pred] = true;
    werr.push_back(std::abs(m.width_error_m));
    herr.push_back(std::abs(m.height_error_m));
    ious.push_back(m.iou);
  }
  for (size_t i = 0; i < truth.size(); ++i)
    if (!tused[i]) s.missed.push_back(static_cast<int>(i));
  for (size_t i = 0; i < pred.size(); ++i)
    if (!pused[i]) s.false_positives.push_back(static_cast<int>(i));
  SetOpeningRates(&s);
  s.median_abs_width_error_m = Median(werr);
  s.max_abs_width_error_m = MaxAbs(werr);
  s.median_abs_height_error_m = Median(herr);
  s.max_abs_height_error_m = MaxAbs(herr);
  if (!ious.empty()) s.mean_iou = std::accumulate(ious.begin(), ious.end(), 0.0) / ious.size();
  return s;
}

// ---------------------------------------------------------------- rooms

namespace {

// The distinct labels of both sides and counts[t][p] (last column: predicted -1).
void CountRooms(const std::vector<int32_t>& truth_room, const std::vector<int32_t>& pred_room,
                RoomScores* s) {
  for (int32_t t : truth_room)
    if (t >= 0) s->truth_ids.push_back(t);
  for (int32_t p : pred_room)
    if (p >= 0) s->pred_ids.push_back(p);
  for (auto* v : {&s->truth_ids, &s->pred_ids}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  const size_t nt = s->truth_ids.size(), np = s->pred_ids.size();
  auto index_of = [](const std::vector<int32_t>& ids, int32_t v) {
    return static_cast<size_t>(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin());
  };
  s->counts.assign(nt, std::vector<int64_t>(np + 1, 0));
  for (size_t i = 0; i < truth_room.size(); ++i) {
    if (truth_room[i] < 0) continue;
    size_t t = index_of(s->truth_ids, truth_room[i]);
    size_t p = pred_room[i] >= 0 ? index_of(s->pred_ids, pred_room[i]) : np;
    ++s->counts[t][p];
  }
  s->row_totals.assign(nt, 0);
  for (size_t t = 0; t < nt; ++t)
    s->row_totals[t] = std::accumulate(s->counts[t].begin(), s->counts[t].end(), int64_t{0});
}

// Each segment's majority truth room, and each truth room's primary segment
// (the largest whose majority it is).
void AssignSegments(RoomScores* s) {
  const size_t nt = s->truth_ids.size(), np = s->pred_ids.size();
  s->pred_majority.assign(np, -1);
  for (size_t p = 0; p < np; ++p) {
    int64_t best = 0;
    for (size_t t = 0; t < nt; ++t)
      if (s->counts[t][p] > best) {
        best = s->counts[t][p];
        s->pred_majority[p] = static_cast<int>(t);
      }
  }
  s->primary.assign(nt, -1);
  for (size_t p = 0; p < np; ++p) {
    int t = s->pred_majority[p];
    if (t < 0) continue;
    int& cur = s->primary[t];
    if (cur < 0 || s->counts[t][p] > s->counts[t][cur]) cur = static_cast<int>(p);
  }
}

// The row-normalised matrix, found rooms and the shares of points.
void RoomShares(double found_min_share, RoomScores* s) {
  const size_t nt = s->truth_ids.size(), np = s->pred_ids.size();
  std::vector<int> column_of(np, -1);  // room column, or -1 for over-segmentation
  for (size_t t = 0; t < nt; ++t)
    if (s->primary[t] >= 0) column_of[s->primary[t]] = static_cast<int>(t);
  int64_t total = 0, correct = 0, majority = 0, over = 0, unlabelled = 0;
  s->matrix.assign(nt, std::vector<double>(nt + 2, 0.0));
  s->found.assign(nt, false);
  for (size_t t = 0; t < nt; ++t) {
    std::vector<int64_t> row(nt + 2, 0);
    for (size_t p = 0; p < np; ++p) {
      int64_t c = s->counts[t][p];
      row[column_of[p] >= 0 ? column_of[p] : nt] += c;
      if (s->pred_majority[p] == static_cast<int>(t)) majority += c;
    }
    row[nt + 1] = s->counts[t][np];
    const int64_t n = s->row_totals[t];
    for (size_t j = 0; j < nt + 2; ++j) s->matrix[t][j] = n > 0 ? double(row[j]) / n : 0.0;
    total += n;
    correct += row[t];
    over += row[nt];
    unlabelled += row[nt + 1];
    if (s->primary[t] >= 0 && n > 0 &&
        double(s->counts[t][s->primary[t]]) >= found_min_share * double(n) - 1e-9) {
      s->found[t] = true;
      ++s->found_count;
    }
  }
  s->correct_share = Ratio(correct, total);
  s->majority_share = Ratio(majority, total);
  s->over_segmentation_share = Ratio(over, total);
  s->unlabelled_share = Ratio(unlabelled, total);
}

}  // namespace

RoomScores ScoreRooms(const std::vector<int32_t>& truth_room, const std::vector<int32_t>& pred_room,
                      double found_min_share) {
  if (truth_room.size() != pred_room.size())
    throw Error("evaluate", "",
                "room labels differ in length: " + std::to_string(truth_room.size()) +
                    " truth vs " + std::to_string(pred_room.size()) + " predicted");
  RoomScores s;
  CountRooms(truth_room, pred_room, &s);
  AssignSegments(&s);
  RoomShares(found_min_share, &s);
  return s;
}

}  // namespace scan2bim::eval
