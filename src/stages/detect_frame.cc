#include "scan2bim/stages/detect_frame.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "internal/frame_directions.h"
#include "internal/point_ops.h"
#include "internal/scan_pattern.h"
#include "internal/up_evidence.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"

namespace scan2bim {

void FrameOptions::Check() const { CheckOptionRanges("frame", *this); }

namespace {

using stages::internal::Direction;
using stages::internal::Directions;
using stages::internal::NearestDominant;
using stages::internal::ScanPatternUp;

// The up axis among the dominant directions: those whose horizontal surfaces
// stand a storey apart in at least this share of the best one's cells ...
constexpr double kStoreyShareRatio = 0.5;
constexpr double kMinStoreyShare = 0.4;  // ... when the best one shows storeys clearly
// The up sign flips on evidence beyond this normalised score (UpEvidence::Score).
constexpr double kMinSignScore = 0.2;
// Extents within this factor of the smallest are ambiguous (a room 3 m deep
// and 2.6 m high); another direction wins there by this much more evidence.
constexpr double kAmbiguousExtent = 1.5;
constexpr double kEvidenceMargin = 0.5;
// Indoor scans span metres to a few hundred metres, sampled at mm to cm: the
// units putting extent and spacing inside these ranges (metres) win.
constexpr double kMinIndoorExtentM = 1.5, kMaxIndoorExtentM = 300.0;
constexpr double kMinSpacingM = 0.0005, kMaxSpacingM = 0.08;
// Extent priors of the smallest-extent rule: z is the conventional up axis,
// then y (depth cameras, some viewers); x rarely.
constexpr double kPriorY = 1.3, kPriorX = 1.6;
// An organized (depth-camera) frame's up is within this of its -y.
constexpr double kCameraTiltDeg = 45.0;

Eigen::Vector3d AxisVector(const std::string& name) {
  double s = name[0] == '-' ? -1.0 : 1.0;
  char c = name.back();
  return s * (c == 'x'   ? Eigen::Vector3d::UnitX()
              : c == 'y' ? Eigen::Vector3d::UnitY()
                         : Eigen::Vector3d::UnitZ());
}

std::string AxisName(const Eigen::Vector3d& d) {
  int i;
  d.cwiseAbs().maxCoeff(&i);
  std::string s = d(i) < 0 ? "-" : "";
  return s + "xyz"[i];
}

// Robust extent (1st to 99th percentile) of the points along a direction.
double RobustExtent(const std::vector<Eigen::Vector3f>& pts, const Eigen::Vector3d& d,
                    double* lo = nullptr, double* hi = nullptr) {
  std::vector<double> v(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) v[i] = d.dot(pts[i].cast<double>());
  const double l = NthSmallest(&v, v.size() / 100);
  const double h = NthSmallest(&v, v.size() - 1 - v.size() / 100);
  if (lo) *lo = l;
  if (hi) *hi = h;
  return h - l;
}

// Units whose interpretation gives an indoor-plausible size and spacing.
std::string DetectUnits(double max_extent, double spacing, std::string* reason) {
  struct U {
    const char* name;
    double scale;
  } units[] = {{"m", 1.0}, {"mm", 0.001}, {"cm", 0.01}};
  auto outside = [](double x, double lo, double hi) {
    if (x <= 0) return 1e9;
    return x < lo ? std::log(lo / x) : x > hi ? std::log(x / hi) : 0.0;
  };
  std::string best = "m";
  double best_score = std::numeric_limits<double>::infinity();
  for (const U& u : units) {
    double score = outside(max_extent * u.scale, kMinIndoorExtentM, kMaxIndoorExtentM) +
                   outside(spacing * u.scale, kMinSpacingM, kMaxSpacingM);
    if (score < best_score - 1e-9) {
      best_score = score;
      best = u.name;
    }
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "extent %.4g and spacing %.3g file units fit %s best", max_extent,
                spacing, best.c_str());
  *reason = buf;
  return best;
}

// Furniture tops and doorways stand on floors: the evidence along `up`,
// with the wall directions taken from every near-vertical normal.
stages::internal::UpEvidence Evidence(const std::vector<Eigen::Vector3f>& sample,
                                      const std::vector<Eigen::Vector3f>& normals,
                                      const Eigen::Vector3d& up) {
  const Eigen::Matrix3d rot =
      Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double m = Radians(stages::internal::RefineManhattanDeg(normals, rot, 0.0));
  const std::vector<Eigen::Vector3d> walls = {
      rot.transpose() * Eigen::Vector3d(std::cos(m), std::sin(m), 0),
      rot.transpose() * Eigen::Vector3d(-std::sin(m), std::cos(m), 0)};
  return stages::internal::UpSignEvidence(sample, normals, up, walls);
}

// Positive along its file axis.
Eigen::Vector3d FileSigned(const Eigen::Vector3d& d) {
  int i;
  d.cwiseAbs().maxCoeff(&i);
  return d(i) < 0 ? -d : d;
}

// The up axis of a cloud without a scan pattern. Storeys are lower than they
// are wide: the dominant direction with the smallest extent (preferring the
// conventional z, then y), among those along which the horizontal surfaces
// stand a storey height apart (a two-storey block 4 m deep and 6 m high, or a
// corridor, is taller than wide). A room about as deep as high leaves the
// extents ambiguous: then the direction with the clearly strongest evidence
// of standing on a floor wins.
Eigen::Vector3d AutoUpAxis(const std::vector<Eigen::Vector3f>& sample,
                           const std::vector<Eigen::Vector3f>& normals, const Direction dirs[3],
                           std::string* why) {
  double share[3] = {0, 0, 0}, best_share = 0;
  for (int k = 0; k < 3; ++k) {
    if (dirs[k].support == 0) continue;
    share[k] = stages::internal::StoreyShare(sample, normals, dirs[k].d);
    best_share = std::max(best_share, share[k]);
  }
  LogVerbose("frame: storey-height share " + std::to_string(share[0]) + " " +
             std::to_string(share[1]) + " " + std::to_string(share[2]));
  const bool by_storey = best_share >= kMinStoreyShare;
  std::optional<double> extent[3];  // none: no support, or no storeys along it
  int best = -1;
  for (int k = 0; k < 3; ++k) {
    if (dirs[k].support == 0) continue;
    if (by_storey && share[k] < kStoreyShareRatio * best_share) continue;
    Eigen::Vector3d a = dirs[k].d.cwiseAbs();
    double prior = a.z() >= a.maxCoeff() ? 1.0 : a.y() >= a.maxCoeff() ? kPriorY : kPriorX;
    extent[k] = RobustExtent(sample, dirs[k].d) * prior;
    if (best < 0 || *extent[k] < *extent[best]) best = k;
  }
  if (best < 0) {
    *why = "no dominant direction";
    return Eigen::Vector3d::UnitZ();
  }
  int chosen = best;
  double evidence[3] = {0, 0, 0};
  auto ambiguous = [&](int k) {
    return extent[k] && *extent[k] <= kAmbiguousExtent * *extent[best];
  };
  for (int k = 0; k < 3; ++k)
    if (ambiguous(k))
      evidence[k] = std::abs(Evidence(sample, normals, FileSigned(dirs[k].d)).Score());
  for (int k = 0; k < 3; ++k)
    if (ambiguous(k) && evidence[k] > evidence[chosen] + kEvidenceMargin) chosen = k;
  *why = "smallest-extent dominant direction";
  bool excluded = false;
  for (int k = 0; k < 3; ++k) excluded |= dirs[k].support > 0 && !extent[k];
  if (excluded) *why += " with slabs a storey apart";
  if (chosen != best) *why = "dominant direction with furniture tops and doorways";
  return FileSigned(dirs[chosen].d);
}

// The sign of an up axis: flipped on clear evidence only.
Eigen::Vector3d UpSign(const std::vector<Eigen::Vector3f>& sample,
                       const std::vector<Eigen::Vector3f>& normals, const Eigen::Vector3d& up,
                       std::string* why) {
  const stages::internal::UpEvidence ev = Evidence(sample, normals, up);
  LogVerbose("frame: up evidence: " + ev.Describe());
  const double score = ev.Score();
  if (score < -kMinSignScore) {
    *why += ", flipped: " + ev.Describe();
    return -up;
  }
  if (score > kMinSignScore) *why += ", sign: " + ev.Describe();
  return up;
}

// Below these, a cloud has no room to model and the later stages would work on
// nothing: a spread (standard deviation) under 1e-6 file units is one position
// (float resolution of coordinates near 1); across a line under 1e-3 of the
// spread along it is a line (a 20 m corridor would be 2 cm thick).
constexpr double kMinSpread = 1e-6;
constexpr double kMinLineRatio = 1e-3;

// Throws when the points all lie at one position or along one line.
void CheckSpread(const std::vector<Eigen::Vector3f>& sample, const std::string& path,
                 size_t points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : sample) mean += p.cast<double>();
  mean /= static_cast<double>(sample.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : sample) {
    Eigen::Vector3d d = p.cast<double>() - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(sample.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const double along = std::sqrt(std::max(0.0, es.eigenvalues()(2)));
  const double across = std::sqrt(std::max(0.0, es.eigenvalues()(1)));
  char buf[200];
  if (along < kMinSpread) {
    std::snprintf(buf, sizeof buf, "all %zu points lie at one position: nothing to model", points);
    throw Error("frame", path, buf);
  }
  if (across < kMinLineRatio * along) {
    std::snprintf(buf, sizeof buf,
                  "the points lie along one line (spread %.3g across it, %.3g along it, file "
                  "units): nothing to model",
                  across, along);
    throw Error("frame", path, buf);
  }
}

// Every stride-th point.
std::vector<Eigen::Vector3f> Sample(const PointCloud& cloud, size_t stride) {
  std::vector<Eigen::Vector3f> sample;
  for (size_t i = 0; i < cloud.size(); i += stride) sample.push_back(cloud.points[i]);
  return sample;
}

// The file's units (given, or detected from the sample's extent and spacing)
// and their scale to metres.
void SetUnits(const std::vector<Eigen::Vector3f>& sample, const FrameOptions& options,
              FrameResult* r) {
  double max_extent = 0;
  for (int a = 0; a < 3; ++a)
    max_extent = std::max(max_extent, RobustExtent(sample, Eigen::Vector3d::Unit(a)));
  Frame& f = r->frame;
  if (options.units == "auto") {
    f.units = DetectUnits(max_extent, r->median_spacing, &r->units_reason);
  } else {
    f.units = options.units;
    r->units_reason = "given";
  }
  f.scale = f.units == "mm" ? 0.001 : f.units == "cm" ? 0.01 : 1.0;
}

// The up axis in file coordinates: given, a depth camera's -y, or from the
// scan's shape, its scan pattern and the evidence of standing on a floor.
// The tests measure in metres (storey heights, furniture tops): `sample` is
// in metres, file units times `scale`.
Eigen::Vector3d ChooseUp(const PointCloud& cloud, size_t stride, double scale,
                         const std::vector<Eigen::Vector3f>& sample,
                         const std::vector<Eigen::Vector3f>& normals, const Direction dirs[3],
                         const FrameOptions& options, std::string* reason) {
  if (options.up != "auto") {
    *reason = "given";
    return NearestDominant(dirs, AxisVector(options.up),
                           std::cos(Radians(options.axis_tolerance_deg)));
  }
  if (cloud.organized()) {
    // A depth camera frame: y points down; a tilted camera is off by < 45 deg.
    *reason = "organized depth-camera frame (y down)";
    return NearestDominant(dirs, -Eigen::Vector3d::UnitY(), std::cos(Radians(kCameraTiltDeg)));
  }
  Eigen::Vector3d up = AutoUpAxis(sample, normals, dirs, reason);
  std::string why;
  Eigen::Vector3d pattern_up;
  if (ScanPatternUp(cloud, stride, scale, sample, dirs, &pattern_up, &why)) {
    up = pattern_up;
    *reason = why;
  }
  return UpSign(sample, normals, up, reason);
}

// The rotation taking `up` to +z, and the translation of georeferenced files.
void SetAxes(const PointCloud& cloud, const Eigen::Vector3d& up, Frame* f) {
  f->up_in_file = up.normalized();
  f->up_axis = AxisName(f->up_in_file);
  f->rotation = Eigen::Quaterniond::FromTwoVectors(f->up_in_file, Eigen::Vector3d::UnitZ())
                    .toRotationMatrix();
  // The working cloud is float: georeferenced coordinates (the reader's offset)
  // are shifted to near zero, then the offset's height along the file's up
  // axis is put back, so heights stay those of the file (a tilt of 1e-4 would
  // turn a northing of 5,000 km into 500 m of height).
  if (!cloud.offset.isZero()) {
    f->translation = -f->scale * (f->rotation * cloud.offset);
    f->translation.z() += f->scale * AxisVector(f->up_axis).dot(cloud.offset);
  }
}

// The Manhattan angle: the best-supported direction that is not up, seen in
// the working frame, refined on every wall normal.
void SetManhattan(const Directions& dirs, const std::vector<Eigen::Vector3f>& normals, Frame* f) {
  f->manhattan_found = dirs.manhattan;
  if (!dirs.manhattan) return;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  size_t best = 0;
  for (const Direction& d : dirs.d) {
    if (std::abs(d.d.dot(f->up_in_file)) > 0.5 || d.support <= best) continue;
    best = d.support;
    h = f->rotation * d.d;
  }
  double deg = Degrees(std::atan2(h.y(), h.x()));
  deg = stages::internal::RefineManhattanDeg(normals, f->rotation, deg);
  f->manhattan_deg = std::fmod(std::fmod(deg, 90.0) + 90.0, 90.0);
  if (best == 0) f->manhattan_found = false;
}

}  // namespace

FrameResult DetectFrame(const PointCloud& cloud, const FrameOptions& options, size_t thinning) {
  options.Check();
  if (cloud.size() < 10)
    throw Error("frame", cloud.source_path,
                "too few points (" + std::to_string(cloud.size()) + ", at least 10 needed)");
  FrameResult r;
  const size_t stride = std::max<size_t>(1, cloud.size() / options.sample_points);
  const std::vector<Eigen::Vector3f> sample = Sample(cloud, stride);
  CheckSpread(sample, cloud.source_path, cloud.size());
  std::vector<Eigen::Vector3f> normals;
  std::vector<float> curvature;
  {  // one kd-tree for the spacing and the normals
    stages::internal::NeighbourTable table(sample, options.normal_k);
    // Spacing of a thinned surface sample grows with the square root of the thinning.
    r.median_spacing = table.MedianSpacing(20000) / std::sqrt(double(stride) * double(thinning));
    SetUnits(sample, options, &r);
    table.PcaNormals({}, options.normal_k, &normals, &curvature, nullptr, nullptr);
  }
  const Directions dirs =
      stages::internal::DominantDirections(stages::internal::DirectionVotes(normals, curvature));
  // A centimetre file measured in file units would see storeys and
  // furniture tops 100 times too small (scaling by 1 changes nothing).
  Frame& f = r.frame;
  std::vector<Eigen::Vector3f> metric = sample;
  for (auto& p : metric) p *= static_cast<float>(f.scale);
  const Eigen::Vector3d up =
      ChooseUp(cloud, stride, f.scale, metric, normals, dirs.d, options, &r.up_reason);
  SetAxes(cloud, up, &f);
  SetManhattan(dirs, normals, &f);
  LogVerbose("frame: units " + f.units + " (" + r.units_reason + "), up " + f.up_axis + " (" +
             r.up_reason + ")");
  return r;
}

}  // namespace scan2bim
