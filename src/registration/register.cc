#include "scan2bim/registration/register.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include "internal/free_space.h"
#include "internal/icp.h"
#include "internal/kdtree.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"

namespace scan2bim {
// The registration module's private helpers (src/registration/internal/).
namespace reg = registration::internal;

namespace {

using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::Vector3f;
constexpr size_t kMaxIcpPoints = 60000, kMaxShortIcpPoints = 8000, kMaxTargetPoints = 250000;

Matrix4d Translation(const Vector3d& t) {
  Matrix4d T = Matrix4d::Identity();
  T.topRightCorner<3, 1>() = t;
  return T;
}

std::vector<Vector3f> Transformed(const std::vector<Vector3f>& pts, const Matrix4d& T) {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const Vector3d t = T.topRightCorner<3, 1>();
  std::vector<Vector3f> out(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) out[i] = (R * pts[i].cast<double>() + t).cast<float>();
  return out;
}

// A seeded random subset of at most n points (order kept).
std::vector<Vector3f> Subsample(const std::vector<Vector3f>& pts, size_t n, uint64_t seed) {
  if (pts.size() <= n) return pts;
  std::vector<size_t> idx(pts.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::mt19937_64 rng(seed);
  for (size_t i = 0; i < n; ++i) std::swap(idx[i], idx[i + rng() % (idx.size() - i)]);
  idx.resize(n);
  std::sort(idx.begin(), idx.end());
  std::vector<Vector3f> out;
  out.reserve(n);
  for (size_t i : idx) out.push_back(pts[i]);
  return out;
}

// Points (without offset) -> z-up metric frame with the Manhattan directions on the axes.
Matrix4d CanonicalFrame(const PointCloud& cloud, const FrameOptions& fo, bool* manhattan) {
  const FrameResult fr = DetectFrame(cloud, fo);
  Matrix4d W = Matrix4d::Identity();
  W.topLeftCorner<3, 3>() = fr.frame.scale * fr.frame.rotation;
  // The frame's translation applies to file coordinates (it removes a
  // georeferencing offset); these points are already without the offset.
  W.topRightCorner<3, 1>() = Vector3d::Zero();
  *manhattan = fr.frame.manhattan_found && std::isfinite(fr.frame.manhattan_deg);
  const double m = *manhattan ? fr.frame.manhattan_deg : 0.0;
  Matrix4d Z = Matrix4d::Identity();
  Z.topLeftCorner<3, 3>() = Eigen::AngleAxisd(-m * kDeg, Vector3d::UnitZ()).toRotationMatrix();
  return Z * W;
}

double PoseDistance(const Matrix4d& a, const Matrix4d& b) {  // metres + 0.1 m per degree
  const Eigen::Matrix3d d = a.topLeftCorner<3, 3>().transpose() * b.topLeftCorner<3, 3>();
  const double ang = Eigen::AngleAxisd(d).angle() / kDeg;
  return (a.topRightCorner<3, 1>() - b.topRightCorner<3, 1>()).norm() + 0.1 * ang;
}

// Rays of (a subsample of) a cloud from its own sensor origins, moved by G.
void AddFreeSpace(const PointCloud& c, const Matrix4d& G, reg::FreeSpace* free) {
  if (c.sensor_origins.empty()) return;
  const size_t step = std::max<size_t>(1, c.size() / 60000);
  std::vector<std::vector<Vector3f>> by_origin(c.sensor_origins.size());
  for (size_t i = 0; i < c.size(); i += step) {
    const int32_t k = c.origin_index.empty() ? 0 : c.origin_index[i];
    if (k >= 0 && static_cast<size_t>(k) < by_origin.size()) by_origin[k].push_back(c.points[i]);
  }
  for (size_t k = 0; k < by_origin.size(); ++k)
    free->AddRays(Transformed({c.sensor_origins[k]}, G)[0], Transformed(by_origin[k], G), 0.2);
}

// Share of the source points (under T) inside the target's free space and
// away from every target surface; NaN without free-space information.
double Conflict(const std::vector<Vector3f>& src, const Matrix4d& T, const reg::IcpTarget& tgt,
                const reg::FreeSpace& free) {
  if (free.empty() || src.empty()) return std::nan("");
  size_t n = 0;
  float d2;
  for (const Vector3f& q : Transformed(src, T))
    n += free.Free(q) && tgt.tree->Nearest(q, 0.15f, &d2) < 0;
  return static_cast<double>(n) / src.size();
}

}  // namespace

void RegistrationOptions::Check() const {
  CheckOptionRanges("register", *this);
  if (icp_start_dist_m < icp_min_dist_m)
    throw Error("register", "", "reg_icp_start_dist_m must be >= reg_icp_min_dist_m");
  if (fine_cell_m > coarse_cell_m)
    throw Error("register", "", "reg_fine_cell_m must be <= reg_coarse_cell_m");
}

std::vector<PointPair> ReadPointPairs(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("register", path, "cannot open the correspondence file");
  std::vector<PointPair> pairs;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ls(line);
    PointPair p;
    if (!(ls >> p.from >> p.to >> p.src.x() >> p.src.y() >> p.src.z() >> p.dst.x() >> p.dst.y() >>
          p.dst.z()))
      throw Error("register", path,
                  "line " + std::to_string(line_no) + ": expected FROM TO xs ys zs xd yd zd");
    pairs.push_back(p);
  }
  return pairs;
}

Matrix4d FitRigid(const std::vector<Vector3d>& src, const std::vector<Vector3d>& dst) {
  if (src.size() != dst.size() || src.size() < 3)
    throw Error("register", "", "a rigid fit needs at least 3 point pairs");
  Eigen::Matrix3Xd a(3, src.size()), b(3, dst.size());
  for (size_t i = 0; i < src.size(); ++i) {
    a.col(i) = src[i];
    b.col(i) = dst[i];
  }
  const Vector3d ca = a.rowwise().mean();
  const Eigen::Matrix3Xd ac = a.colwise() - ca;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(ac * ac.transpose());
  if (svd.singularValues()(1) < 1e-9 * std::max(1.0, svd.singularValues()(0)))
    throw Error("register", "", "the correspondence points are collinear");
  return Eigen::umeyama(a, b, false);
}

namespace {

// Where the alignment of one input starts: `pre` takes its points to the
// frame the candidate poses `inits` (scored by `scores`) start from.
struct Start {
  Matrix4d pre = Matrix4d::Identity();
  std::vector<Matrix4d> inits;
  std::vector<double> scores;
};

// From the point pairs of input i onto earlier inputs (at least 4): their
// rigid fit, into input 0's canonical frame; none when input i has no pairs.
std::optional<Start> CorrespondenceStart(const std::vector<const PointCloud*>& inputs, size_t i,
                                         const std::vector<PointPair>& pairs,
                                         const std::vector<Matrix4d>& transforms,
                                         const Matrix4d& canon0) {
  std::vector<Vector3d> ps, pd;
  for (const PointPair& p : pairs) {
    if (p.from == static_cast<int>(i) && p.to >= 0 && p.to < p.from) {
      ps.push_back(p.src);
      const Matrix4d& Tt = transforms[p.to];
      pd.push_back(Tt.topLeftCorner<3, 3>() * p.dst + Tt.topRightCorner<3, 1>());
    }
  }
  if (ps.empty()) return std::nullopt;
  if (ps.size() < 4)
    throw Error("register", inputs[i]->source_path,
                "input " + std::to_string(i) + " has " + std::to_string(ps.size()) +
                    " point pairs; at least 4 are needed");
  Start s;
  const Matrix4d Tfile = FitRigid(ps, pd);
  s.pre = canon0 * Translation(-inputs[0]->offset) * Tfile * Translation(inputs[i]->offset);
  s.inits.push_back(Matrix4d::Identity());
  s.scores.push_back(1.0);
  return s;
}

// From input i's own canonical frame: the floor-plan search over yaws (90
// degree steps when both inputs are Manhattan, else 5) against the target.
Start AutomaticStart(const PointCloud& input, const std::vector<Vector3f>& target, bool manhattan0,
                     const RegistrationOptions& o, const FrameOptions& fo) {
  Start s;
  bool m = false;
  s.pre = CanonicalFrame(input, fo, &m);
  std::vector<double> yaws;
  const double step = (m && manhattan0) ? 90.0 : 5.0;
  for (double y = 0; y < 360.0 - 1e-9; y += step) yaws.push_back(y);
  const std::vector<Vector3f> sparse =
      reg::VoxelDownsample(Transformed(input.points, s.pre), o.fine_cell_m / 2);
  for (const reg::CoarsePose& c :
       reg::FloorPlanSearch(sparse, reg::VoxelDownsample(target, o.fine_cell_m / 2), yaws, o)) {
    s.inits.push_back(c.T);
    s.scores.push_back(c.score);
  }
  return s;
}

// The best candidate pose after a short ICP, and how distinct it is from
// the best pose elsewhere (0: another pose ranks as high, 1: none close).
struct Ranked {
  size_t best = 0;
  double distinct = 0;
  Matrix4d T = Matrix4d::Identity();
};

Ranked RankCandidates(const reg::IcpSource& src_short, const reg::IcpTarget& tgt,
                      const reg::FreeSpace& free, const std::vector<Matrix4d>& inits,
                      const RegistrationOptions& o) {
  std::vector<reg::IcpResult> shortlist;
  const size_t n_try = std::min<size_t>(inits.size(), o.coarse_candidates);
  for (size_t c = 0; c < n_try; ++c)
    shortlist.push_back(reg::RunIcp(src_short, tgt, inits[c], o, 15));
  // Overlap rewards matching walls; conflict penalises walls where the
  // target saw through (a symmetric room's wrong turn, another room).
  std::vector<double> rank(shortlist.size());
  Ranked r;
  for (size_t c = 0; c < shortlist.size(); ++c) {
    const double conflict = Conflict(src_short.points, shortlist[c].T, tgt, free);
    rank[c] = shortlist[c].overlap - (std::isnan(conflict) ? 0.0 : 2 * conflict);
    if (rank[c] > rank[r.best]) r.best = c;
  }
  double second = 0;
  for (size_t c = 0; c < shortlist.size(); ++c)
    if (PoseDistance(shortlist[c].T, shortlist[r.best].T) > 0.3) second = std::max(second, rank[c]);
  r.distinct = rank[r.best] > 0 ? std::clamp(1.0 - second / rank[r.best], 0.0, 1.0) : 0.0;
  r.T = shortlist[r.best].T;
  return r;
}

// Scores the final ICP into pr: its figures, a confidence, the free-space
// conflict, and whether (and why not) it is accepted.
void JudgeAlignment(const reg::IcpResult& fin, double distinct, double conflict,
                    const RegistrationOptions& o, PairResult* pr) {
  pr->rms_m = fin.rms_m;
  pr->overlap = fin.overlap;
  pr->overlap_all = fin.overlap_all;
  pr->iterations = fin.iterations;
  // A heuristic in [0, 1]: each factor is 1 when ideal and 0.5 at its limit.
  pr->confidence = std::min(1.0, fin.overlap / (2 * o.min_overlap)) *
                   std::max(0.0, 1.0 - 0.5 * fin.rms_m / o.max_rms_m) * (0.5 + 0.5 * distinct);
  pr->conflict = conflict;
  const bool conflicted = !std::isnan(pr->conflict) && pr->conflict > o.max_conflict;
  if (!std::isnan(pr->conflict))
    pr->confidence *= std::max(0.0, 1.0 - 0.5 * pr->conflict / o.max_conflict);
  pr->ok = fin.overlap >= o.min_overlap && fin.rms_m <= o.max_rms_m && !conflicted;
  if (pr->ok) return;
  std::ostringstream why;
  why.precision(3);
  if (fin.overlap < o.min_overlap)
    why << "overlap " << fin.overlap << " < reg_min_overlap " << o.min_overlap;
  else if (conflicted)
    why << "overlap " << fin.overlap << " but " << 100 * pr->conflict
        << "% of the points lie where the target saw free space (> reg_max_conflict "
        << o.max_conflict << "): the clouds do not show the same place";
  else
    why << "RMS " << fin.rms_m << " m > reg_max_rms_m " << o.max_rms_m;
  pr->reason = why.str();
}

}  // namespace

RegistrationResult RegisterClouds(const std::vector<const PointCloud*>& inputs,
                                  const std::vector<PointPair>& pairs, const RegistrationOptions& o,
                                  const FrameOptions& fo) {
  o.Check();
  RegistrationResult result;
  if (inputs.empty()) return result;
  result.transforms.assign(inputs.size(), Matrix4d::Identity());
  bool manhattan0 = false;
  const Matrix4d canon0 = CanonicalFrame(*inputs[0], fo, &manhattan0);
  auto off = [&](size_t i) { return inputs[i]->offset; };
  // The target: everything registered so far, in input 0's canonical frame.
  std::vector<Vector3f> target =
      reg::VoxelDownsample(Transformed(inputs[0]->points, canon0), o.voxel_m);
  reg::FreeSpace free(o.free_voxel_m);
  AddFreeSpace(*inputs[0], canon0, &free);
  for (size_t i = 1; i < inputs.size(); ++i) {
    PairResult pr;
    pr.source = static_cast<int>(i);
    pr.target = i == 1 ? "0" : "merged 0.." + std::to_string(i - 1);
    const reg::IcpTarget tgt(Subsample(target, kMaxTargetPoints, o.seed));
    // Points of input i (without offset) -> canonical frame 0, coarse estimate.
    std::optional<Start> start = CorrespondenceStart(inputs, i, pairs, result.transforms, canon0);
    pr.method = start ? "correspondences" : "automatic";
    if (!start) start = AutomaticStart(*inputs[i], target, manhattan0, o, fo);
    if (start->inits.empty()) {
      pr.reason = "no wall structure found for the floor-plan search";
      result.pairs.push_back(pr);
      result.ok = false;
      continue;
    }
    const Matrix4d& pre = start->pre;
    const std::vector<Vector3f> src =
        reg::VoxelDownsample(Transformed(inputs[i]->points, pre), o.voxel_m);
    const reg::IcpSource src_icp(Subsample(src, kMaxIcpPoints, o.seed + i));
    // Rank the coarse poses by a short ICP; keep the best by overlap.
    const reg::IcpSource src_short(Subsample(src, kMaxShortIcpPoints, o.seed + 7 * i));
    const Ranked ranked = RankCandidates(src_short, tgt, free, start->inits, o);
    const reg::IcpResult fin = reg::RunIcp(src_icp, tgt, ranked.T, o, o.icp_max_iterations);
    pr.coarse_score = start->scores[ranked.best];
    JudgeAlignment(fin, ranked.distinct, Conflict(src_icp.points, fin.T, tgt, free), o, &pr);
    if (!pr.ok) result.ok = false;
    const Matrix4d G = fin.T * pre;  // input points -> canonical frame 0
    result.transforms[i] = Translation(off(0)) * canon0.inverse() * G * Translation(-off(i));
    LogVerbose("register: input " + std::to_string(i) + " (" + pr.method + "): overlap " +
               std::to_string(pr.overlap) + ", RMS " + std::to_string(pr.rms_m) + " m, " +
               std::to_string(pr.iterations) + " ICP iterations");
    if (pr.ok) AddFreeSpace(*inputs[i], G, &free);
    std::vector<Vector3f> moved = Transformed(inputs[i]->points, G);
    target.insert(target.end(), moved.begin(), moved.end());
    target = reg::VoxelDownsample(target, o.voxel_m);
    result.pairs.push_back(pr);
  }
  return result;
}

PointCloud MergeClouds(const std::vector<const PointCloud*>& inputs,
                       const std::vector<Matrix4d>& transforms, double voxel_m) {
  PointCloud out;
  if (inputs.empty()) return out;
  out.offset = inputs[0]->offset;
  std::vector<int32_t> station;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const PointCloud& c = *inputs[i];
    // Into input 0's float coordinates: T on file coordinates, minus offset 0.
    const Matrix4d T = Translation(-out.offset) * transforms[i] * Translation(c.offset);
    std::vector<Vector3f> pts = Transformed(c.points, T);
    if (voxel_m > 0) pts = reg::VoxelDownsample(pts, voxel_m);
    out.points.insert(out.points.end(), pts.begin(), pts.end());
    station.insert(station.end(), pts.size(), static_cast<int32_t>(i));
    // One origin per input, so that `station` (the PLY convention: an index
    // into the sensor origins) is the input index: the first known origin,
    // else the input's coordinate origin.
    const Vector3f o = c.sensor_origins.empty() ? Vector3f::Zero() : c.sensor_origins[0];
    out.sensor_origins.push_back(Transformed({o}, T)[0]);
  }
  out.origin_index = station;
  out.int_fields["station"] = std::move(station);
  out.format = "merged";
  out.fields = {"x", "y", "z", "station"};
  return out;
}

nlohmann::json RegistrationToJson(const RegistrationResult& r) {
  nlohmann::json j;
  j["ok"] = r.ok;
  j["pairs"] = nlohmann::json::array();
  for (const PairResult& p : r.pairs)
    j["pairs"].push_back(
        {{"source", p.source},
         {"target", p.target},
         {"method", p.method},
         {"rms_m", p.rms_m},
         {"overlap", p.overlap},
         {"overlap_all_points", p.overlap_all},
         {"confidence", p.confidence},
         {"free_space_conflict",
          std::isnan(p.conflict) ? nlohmann::json(nullptr) : nlohmann::json(p.conflict)},
         {"coarse_score", p.coarse_score},
         {"icp_iterations", p.iterations},
         {"ok", p.ok},
         {"reason", p.reason}});
  return j;
}

LocalAlignment AlignLocal(const std::vector<Vector3f>& source, const std::vector<Vector3f>& target,
                          const Matrix4d& init, const RegistrationOptions& o) {
  if (source.size() < 10 || target.size() < 10)
    throw Error("register", "", "local alignment needs at least 10 points in both clouds");
  const reg::IcpTarget tgt(target);
  const reg::IcpSource src(source);
  const reg::IcpResult r = reg::RunIcp(src, tgt, init, o, o.icp_max_iterations);
  LocalAlignment out;
  out.T = r.T;
  out.rms_m = r.rms_m;
  out.overlap = r.overlap_all;
  out.iterations = r.iterations;
  return out;
}

}  // namespace scan2bim
