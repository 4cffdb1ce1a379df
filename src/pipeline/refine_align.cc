// refine-openings, the pose of a dense cloud before ICP (paper 001 section 4:
// a coarse registration, there from 4+ picked points, then ICP). Automatic:
// the cloud's wall plane and in-plane axes are turned onto an opening's wall,
// the shift in the wall plane is searched on depth images (cells of the wall
// plane holding the mean depth behind / in front of the face) against the
// TLS points around each opening; the best agreement picks the opening.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "internal/refine.h"
#include "internal/refine_axes.h"
#include "internal/refine_depth.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/registration/register.h"
#include "scan2bim/stages/preprocess.h"

namespace scan2bim {
namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::Vector3f;
using pipeline::internal::Band;
using pipeline::internal::Cell;
using pipeline::internal::Cells;
using pipeline::internal::ClampDepth;
using pipeline::internal::Grid;
using pipeline::internal::Inside;
using pipeline::internal::LocalFrame;
using pipeline::internal::MakeAxes;
using pipeline::internal::Normals;
using pipeline::internal::Oriented;
using pipeline::internal::Rect;
using pipeline::internal::Score;
using pipeline::internal::WallAxes;
using pipeline::internal::WallCandidates;
// The TLS depth image spans the opening and this much wall around it (a
// close-range capture 1-2 m from the wall sees about 2 m of it).
constexpr double kSearchMarginM = 1.0;
// Fewest relief cells (behind or in front of the wall face) that locate an opening.
constexpr size_t kMinReliefCells = 20;
// Coarse peaks refined at the fine cell, and how far apart they must be (cells).
constexpr int kPeaks = 3, kPeakSeparation = 3, kFineRadius = 3;
// Poses scoring within this of the best are ties: the one that moves the
// cloud least wins (identical windows along a wall).
constexpr double kTieScore = 0.03;
// auto: the given pose is kept when it scores within this of the searched one.
constexpr double kGivenSlack = 0.05;

double AngleDeg(const Matrix4d& T) {
  return Degrees(Eigen::AngleAxisd(Matrix3d(T.topLeftCorner<3, 3>())).angle());
}

// The TLS points around opening k, in its local frame.
// The TLS points around opening k, in its local frame, the frame's origin
// first moved onto the TLS wall face (the model's wall plane is a fit over
// the whole wall, off the face here by up to a centimetre or two).
std::vector<Vector3d> TlsLocal(const std::vector<Vector3f>& tls, LocalFrame* f, const Rect& r,
                               double deep, const RefineOptions& o) {
  // The face: points this near the model's plane outside the opening.
  constexpr double kFaceSearchM = 0.05;
  std::vector<Vector3d> out;
  std::vector<double> face;
  const double M = kSearchMarginM;
  for (const Vector3f& p : tls) {
    const Vector3d l = f->ToLocal(p.cast<double>());
    if (l.x() < r.s0 - M || l.x() > r.s1 + M || l.y() < r.z0 - M || l.y() > r.z1 + M) continue;
    out.push_back(l);
    const bool outside = l.x() < r.s0 || l.x() > r.s1 || l.y() < r.z0 || l.y() > r.z1;
    if (outside && std::abs(l.z()) < kFaceSearchM) face.push_back(l.z());
  }
  const double qf = pipeline::internal::Quantile(face, 0.5);
  f->origin += qf * f->n;
  std::vector<Vector3d> kept;
  for (Vector3d l : out) {
    l.z() -= qf;
    if (ClampDepth(&l, deep, o)) kept.push_back(l);
  }
  return kept;
}

struct Candidate {
  Matrix4d T = Matrix4d::Identity();
  double score = -2;
  int opening = -1;
};

// The in-plane search of the cloud (axes `a`) against opening k's TLS image:
// coarse cells over every shift keeping the cloud's middle on the image, the
// best few peaks refined at half the cell.
Candidate SearchOpening(const std::vector<Vector3d>& pts, const WallAxes& a, const LocalFrame& f,
                        const Rect& r, const std::vector<Vector3d>& tls_local, double deep,
                        const RefineOptions& o) {
  Candidate best;
  std::vector<Vector3d> local;
  for (const Vector3d& p : pts) {
    Vector3d l = a.Local(p);
    if (ClampDepth(&l, deep, o)) local.push_back(l);
  }
  const double M = kSearchMarginM, c = o.align_cell_m, cf = 0.5 * c;
  const double s0 = r.s0 - M, z0 = r.z0 - M;
  Grid coarse(s0, z0, r.s1 + M, r.z1 + M, c), fine(s0, z0, r.s1 + M, r.z1 + M, cf);
  for (const Vector3d& l : tls_local) coarse.Add(l), fine.Add(l);
  coarse.FillAndMarkHole(r, deep), fine.FillAndMarkHole(r, deep);
  const Band coarse_band(coarse, r), fine_band(fine, r);
  const Inside coarse_inside(coarse, r), fine_inside(fine, r);
  size_t relief = 0, relief_fine = 0;
  const std::vector<Cell> cc = Cells(local, 0, 0, c, deep, &relief);
  const std::vector<Cell> cfine = Cells(local, 0, 0, cf, deep, &relief_fine);
  if (relief < kMinReliefCells) return best;
  double mi = 0, mj = 0;
  for (const Cell& x : cc) mi += x.i, mj += x.j;
  mi /= static_cast<double>(cc.size()), mj /= static_cast<double>(cc.size());
  std::vector<std::pair<double, std::pair<int, int>>> scores;
  for (int dj = -static_cast<int>(mj); dj < coarse.nz - static_cast<int>(mj); ++dj)
    for (int di = -static_cast<int>(mi); di < coarse.ns - static_cast<int>(mi); ++di)
      scores.push_back({Score(coarse, coarse_band, coarse_inside, cc, di, dj), {di, dj}});
  std::sort(scores.begin(), scores.end(), [](const auto& x, const auto& y) {
    return x.first > y.first || (x.first == y.first && x.second < y.second);
  });
  std::vector<std::pair<int, int>> peaks;
  for (const auto& s : scores) {
    if (static_cast<int>(peaks.size()) >= kPeaks) break;
    bool apart = true;
    for (const auto& p : peaks)
      apart = apart && std::max(std::abs(p.first - s.second.first),
                                std::abs(p.second - s.second.second)) >= kPeakSeparation;
    if (apart) peaks.push_back(s.second);
  }
  const Matrix3d Rl = (Matrix3d() << f.u, Vector3d::UnitZ(), f.n).finished();
  const Matrix3d Rd = (Matrix3d() << a.u, a.up, a.w).finished();
  for (const auto& p : peaks)
    for (int dj = 2 * p.second - kFineRadius; dj <= 2 * p.second + kFineRadius; ++dj)
      for (int di = 2 * p.first - kFineRadius; di <= 2 * p.first + kFineRadius; ++di) {
        const double s = Score(fine, fine_band, fine_inside, cfine, di, dj);
        if (s <= best.score) continue;
        best.score = s;
        // p_world = origin + (s_d + ds) u + (z_d + dz) z + q_d n.
        best.T.setIdentity();
        best.T.topLeftCorner<3, 3>() = Rl * Rd.transpose();
        best.T.topRightCorner<3, 1>() =
            f.origin + (s0 + di * cf) * f.u + Vector3d(0, 0, z0 + dj * cf) - a.d * f.n;
      }
  return best;
}

// The given pose's agreement with opening k (no search).
double GivenScore(const std::vector<Vector3d>& pts, const LocalFrame& f, const Rect& r,
                  const std::vector<Vector3d>& tls_local, double deep, const RefineOptions& o) {
  const double M = kSearchMarginM, cf = 0.5 * o.align_cell_m;
  Grid fine(r.s0 - M, r.z0 - M, r.s1 + M, r.z1 + M, cf);
  for (const Vector3d& l : tls_local) fine.Add(l);
  fine.FillAndMarkHole(r, deep);
  std::vector<Vector3d> local;
  for (const Vector3d& p : pts) {
    Vector3d l = f.ToLocal(p);
    if (ClampDepth(&l, deep, o)) local.push_back(l);
  }
  size_t relief = 0;
  const std::vector<Cell> cells = Cells(local, fine.s0, fine.z0, cf, deep, &relief);
  if (relief < kMinReliefCells) return -1;
  // Cells() indexes from (s0, z0) itself: no shift.
  return Score(fine, Band(fine, r), Inside(fine, r), cells, 0, 0);
}

// Every opening's best searched pose of the cloud (one per wall-axes
// candidate); in auto mode also the given pose's best agreement (*given,
// with the opening it has it at).
std::vector<Candidate> SearchAll(const Oriented& c, const std::vector<WallAxes>& axes,
                                 const BuildingModel& model, const std::vector<Vector3f>& tls,
                                 const std::string& file, const RefineOptions& o, double* given,
                                 int* given_opening) {
  std::vector<Candidate> cands;
  for (size_t k = 0; k < model.openings.size(); ++k) {
    LocalFrame f;
    Rect r;
    double wall_t = 0;
    if (!pipeline::internal::OpeningFrame(model, k, &f, &r, &wall_t)) continue;
    const double deep = -wall_t - o.back_m;
    const std::vector<Vector3d> tl = TlsLocal(tls, &f, r, deep, o);
    if (o.align == "auto") {
      const double g = GivenScore(c.p, f, r, tl, deep, o);
      if (g > *given) *given = g, *given_opening = static_cast<int>(k);
    }
    for (const WallAxes& a : axes) {
      Candidate cand = SearchOpening(c.p, a, f, r, tl, deep, o);
      cand.opening = static_cast<int>(k);
      LogVerbose("refine-openings: " + file + ": opening " + std::to_string(k) + " agreement " +
                 std::to_string(cand.score));
      if (cand.score > -2) cands.push_back(cand);
    }
  }
  return cands;
}

// The best candidate; ties (within kTieScore) go to the one that moves the
// cloud least. Null when there is none.
const Candidate* Pick(const std::vector<Candidate>& cands, const Oriented& c) {
  Vector3d centroid = Vector3d::Zero();
  for (const Vector3d& p : c.p) centroid += p;
  centroid /= static_cast<double>(std::max<size_t>(1, c.p.size()));
  double best = -2;
  for (const Candidate& x : cands) best = std::max(best, x.score);
  const Candidate* pick = nullptr;
  double moved = 0;
  for (const Candidate& x : cands) {
    if (x.score < best - kTieScore) continue;
    const double m =
        (x.T.topLeftCorner<3, 3>() * centroid + x.T.topRightCorner<3, 1>() - centroid).norm();
    if (!pick || m < moved) pick = &x, moved = m;
  }
  return pick;
}

}  // namespace

DensePose AlignDense(const PointCloud& dense, const std::string& file, const BuildingModel& model,
                     const std::vector<Vector3f>& tls, const RefineOptions& o) {
  DensePose out;
  out.file = file;
  if (o.align == "given") return out;
  const Oriented c = Normals(dense);
  std::vector<WallAxes> axes;
  for (const Vector3d& w : WallCandidates(c, o)) {
    WallAxes a;
    if (MakeAxes(c, dense, w, &a)) axes.push_back(a);
  }
  int given_opening = -1;
  const std::vector<Candidate> cands =
      SearchAll(c, axes, model, tls, file, o, &out.given_score, &given_opening);
  const Candidate* pick = Pick(cands, c);
  char buf[200];
  if (!pick || pick->score < o.align_min_score) {
    // auto: a given pose that fits is kept when the search finds nothing.
    if (o.align == "auto" && out.given_score >= o.align_min_score) {
      out.score = out.given_score;
      out.opening = given_opening;
      std::snprintf(buf, sizeof buf,
                    "refine-openings: %s: the coarse search matched nothing (best %.2f); the "
                    "given pose is kept (agreement %.2f)",
                    file.c_str(), pick ? pick->score : 0.0, out.given_score);
      LogWarning(buf);
      return out;
    }
    if (axes.empty())
      throw Error("refine-openings", file,
                  "no wall plane with reveal or sill faces across it in the dense cloud (coarse "
                  "alignment needs them; give --correspondences or --refine-align given)");
    std::snprintf(buf, sizeof buf,
                  "matches no opening of the model: best depth agreement %.2f (needs %.2f); "
                  "give --correspondences",
                  pick ? pick->score : 0.0, o.align_min_score);
    throw Error("refine-openings", file, buf);
  }
  if (o.align == "auto" && out.given_score >= pick->score - kGivenSlack) {
    out.method = "given";
    out.score = out.given_score;
  } else {
    out.method = "coarse";
    out.T = pick->T;
    out.score = pick->score;
  }
  out.opening = pick->opening;
  out.shift_m = out.T.topRightCorner<3, 1>().norm();
  out.angle_deg = AngleDeg(out.T);
  std::snprintf(buf, sizeof buf, "refine-openings: %s: pose %s, agreement %.2f (given %.2f)",
                file.c_str(), out.method.c_str(), out.score, out.given_score);
  LogInfo(buf);
  return out;
}

DensePose PoseFromPairs(const std::vector<Vector3d>& src, const std::vector<Vector3d>& dst,
                        const std::string& file, const RefineOptions& o) {
  DensePose out;
  out.file = file;
  out.method = "correspondences";
  out.pairs = src.size();
  if (src.size() < 4)
    throw Error("refine-openings", file,
                std::to_string(src.size()) + " point pairs; at least 4 are needed");
  try {
    out.T = FitRigid(src, dst);
  } catch (const Error& e) {
    throw Error("refine-openings", file, e.cause());
  }
  double ss = 0;
  size_t worst = 0;
  for (size_t i = 0; i < src.size(); ++i) {
    const double e =
        (out.T.topLeftCorner<3, 3>() * src[i] + out.T.topRightCorner<3, 1>() - dst[i]).norm();
    ss += e * e;
    if (e > out.pairs_max_m) out.pairs_max_m = e, worst = i;
  }
  out.pairs_rms_m = std::sqrt(ss / static_cast<double>(src.size()));
  if (out.pairs_rms_m > o.pairs_max_rms_m) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the point pairs fit a rigid motion with RMS %.1f mm (at most %.1f mm); "
                  "pair %zu is off by %.1f mm",
                  1000 * out.pairs_rms_m, 1000 * o.pairs_max_rms_m, worst + 1,
                  1000 * out.pairs_max_m);
    throw Error("refine-openings", file, buf);
  }
  out.shift_m = out.T.topRightCorner<3, 1>().norm();
  out.angle_deg = AngleDeg(out.T);
  return out;
}

nlohmann::json DensePose::ToJson() const {
  nlohmann::json T_j = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T_j.push_back(T(r, c));
  nlohmann::json j = {{"file", file},
                      {"method", method},
                      {"transform", T_j},
                      {"shift_m", shift_m},
                      {"angle_deg", angle_deg}};
  if (method == "correspondences") {
    j["pairs"] = pairs;
    j["pairs_rms_m"] = pairs_rms_m;
    j["pairs_max_m"] = pairs_max_m;
  } else if (opening >= 0) {
    j["score"] = score;
    j["given_score"] = given_score;
    j["opening"] = opening;
  }
  return j;
}

}  // namespace scan2bim
