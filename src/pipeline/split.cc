// split: storey parts cut inside the slabs, or plan tiles with an overlap.
#include "scan2bim/pipeline/split.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "internal/split.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/checksum.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/math.h"
#include "scan2bim/core/options.h"
#include "scan2bim/formats/point_stream.h"

namespace scan2bim {

void SplitOptions::Check() const { CheckOptionRanges("split", *this); }

namespace {

struct Run {
  int lo = 0, hi = 0;  // empty bins [lo, hi)
};

// The densest bin's centre in [lo, hi) (a floor or ceiling level).
double DensestZ(const std::vector<size_t>& h, int lo, int hi, double z0, double bin) {
  int best = std::max(lo, 0);
  for (int b = std::max(lo, 0); b < std::min<int>(hi, h.size()); ++b)
    if (h[b] > h[best]) best = b;
  return z0 + (best + 0.5) * bin;
}

// Empty runs of the histogram between occupied bins, no longer than a slab.
std::vector<Run> SlabRuns(const std::vector<size_t>& h, size_t total, const SplitOptions& o) {
  const double empty = o.slab_empty_share * static_cast<double>(total) / h.size();
  const int max_bins = static_cast<int>(std::ceil(o.slab_max_m / o.level_bin_m));
  std::vector<Run> runs;
  int b = 0;
  const int n = static_cast<int>(h.size());
  while (b < n && h[b] <= empty) ++b;  // below the lowest floor
  while (b < n) {
    if (h[b] > empty) {
      ++b;
      continue;
    }
    Run r{b, b};
    while (r.hi < n && h[r.hi] <= empty) ++r.hi;
    if (r.hi < n && r.hi - r.lo <= max_bins) runs.push_back(r);  // not above the roof
    b = r.hi;
  }
  return runs;
}

}  // namespace

// Working heights beyond this (100 km) are strays, not storeys: left out of
// the histogram, whose memory would otherwise grow with their distance.
constexpr double kMaxHeightM = 1e5;

void HeightHistogram::Add(float z) {
  if (!(std::abs(z) <= kMaxHeightM)) return;
  const int64_t b = static_cast<int64_t>(std::floor(static_cast<double>(z) / bin_));
  if (h_.empty()) {
    first_ = b;
    h_.assign(1, 0);
  } else if (b < first_) {
    h_.insert(h_.begin(), static_cast<size_t>(first_ - b), 0);
    first_ = b;
  } else if (b - first_ >= static_cast<int64_t>(h_.size())) {
    h_.resize(static_cast<size_t>(b - first_) + 1, 0);
  }
  ++h_[static_cast<size_t>(b - first_)];
  ++total_;
}

std::vector<SplitPart> StoreyParts(const std::vector<float>& z, const SplitOptions& o) {
  HeightHistogram h(o.level_bin_m);
  for (float v : z) h.Add(v);
  return StoreyParts(h, o);
}

std::vector<SplitPart> StoreyParts(const HeightHistogram& hist, const SplitOptions& o) {
  if (hist.total() == 0) return {};
  const std::vector<size_t>& h = hist.counts();
  const double z0 = hist.z0(), bin = hist.bin();
  const size_t total = hist.total();
  std::vector<Run> runs = SlabRuns(h, total, o);
  // The occupied height range (outliers above the roof or below the floor left out).
  const double empty = o.slab_empty_share * static_cast<double>(total) / h.size();
  int first = 0, last = static_cast<int>(h.size());
  while (first < last - 1 && h[first] <= empty) ++first;
  while (last > first + 1 && h[last - 1] <= empty) --last;
  // Keep the slabs that leave storeys of at least min_storey_height_m.
  const int min_bins = static_cast<int>(o.min_storey_height_m / bin);
  std::vector<Run> slabs;
  int start = first;
  for (const Run& r : runs) {
    if (r.lo - start < min_bins) continue;
    slabs.push_back(r);
    start = r.hi;
  }
  if (!slabs.empty() && last - slabs.back().hi < min_bins) slabs.pop_back();
  std::vector<SplitPart> parts(slabs.size() + 1);
  for (size_t k = 0; k < parts.size(); ++k) {
    SplitPart& p = parts[k];
    p.storey = static_cast<int>(k);
    const int lo = k == 0 ? first : slabs[k - 1].hi;
    const int hi = k < slabs.size() ? slabs[k].lo : last;
    // The floor: the densest level of the storey's lower half; the ceiling: of its upper half.
    p.floor_z = DensestZ(h, lo, (lo + hi) / 2, z0, bin);
    p.ceiling_z = DensestZ(h, (lo + hi) / 2, hi, z0, bin);
    // Cut at the slab's mid-height; the part reaches up to overlap_m past
    // it but stays inside the (empty) slab.
    if (k > 0) {
      const Run& s = slabs[k - 1];
      const double mid = z0 + 0.5 * (s.lo + s.hi) * bin, half = 0.5 * (s.hi - s.lo) * bin;
      p.core_min.z() = mid;
      p.min.z() = mid - std::min(o.overlap_m, 0.9 * half);
    }
    if (k < slabs.size()) {
      const Run& s = slabs[k];
      const double mid = z0 + 0.5 * (s.lo + s.hi) * bin, half = 0.5 * (s.hi - s.lo) * bin;
      p.core_max.z() = mid;
      p.max.z() = mid + std::min(o.overlap_m, 0.9 * half);
    }
  }
  return parts;
}

namespace pipeline::internal {

constexpr size_t kBoundsSample = 1000000;  // points sampled for the tile grid's bounds
constexpr double kStrayShare = 0.01;       // share of points beyond the bounds on each side

TileGrid GridOf(const std::vector<Eigen::Vector3f>& w, const SplitOptions& o) {
  // The grid spans the bulk of the points (strays seen through windows far
  // outside left to the outer tiles, which own everything beyond).
  TileGrid g;
  g.tile_m = o.tile_m;
  if (w.empty()) return g;
  for (int a = 0; a < 2; ++a) {
    std::vector<float> v;
    v.reserve(w.size());
    for (const auto& p : w) v.push_back(p[a]);
    std::sort(v.begin(), v.end());
    const double lo = v[static_cast<size_t>(kStrayShare * (v.size() - 1))];
    const double hi = v[static_cast<size_t>((1 - kStrayShare) * (v.size() - 1))];
    g.min[a] = lo;
    (a == 0 ? g.nx : g.ny) = std::max(1, static_cast<int>(std::ceil((hi - lo) / o.tile_m)));
  }
  return g;
}

int TileGrid::Owner(const Eigen::Vector3f& p) const {
  // Clamped as doubles: a stray point far away must not overflow the int.
  auto cell = [&](int a, int n) {
    return static_cast<int>(std::clamp(std::floor((p[a] - min[a]) / tile_m), 0.0, n - 1.0));
  };
  return cell(1, ny) * nx + cell(0, nx);
}

SplitPart TileGrid::Part(int i, int j, double overlap_m) const {
  SplitPart p;
  p.core_min.head<2>() = min + Eigen::Vector2d(i, j) * tile_m;
  p.core_max.head<2>() = min + Eigen::Vector2d(i + 1, j + 1) * tile_m;
  // The outer tiles own everything beyond the bounds (float rounding).
  if (i == 0) p.core_min.x() = -kInf;
  if (j == 0) p.core_min.y() = -kInf;
  if (i == nx - 1) p.core_max.x() = kInf;
  if (j == ny - 1) p.core_max.y() = kInf;
  p.min.head<2>() = p.core_min.head<2>().array() - overlap_m;
  p.max.head<2>() = p.core_max.head<2>().array() + overlap_m;
  return p;
}

bool Inside(const SplitPart& p, const Eigen::Vector3f& q) {
  for (int a = 0; a < 3; ++a)
    if (q[a] < p.min[a] || q[a] > p.max[a]) return false;
  return true;
}

std::string PartName(size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "part_%03zu", k);
  return buf;
}

}  // namespace pipeline::internal

namespace {

nlohmann::json Bound(const Eigen::Vector3d& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int a = 0; a < 3; ++a)
    j.push_back(std::isinf(v[a]) ? nlohmann::json(nullptr) : nlohmann::json(v[a]));
  return j;
}

nlohmann::json FrameJson(const FrameResult& f) {
  nlohmann::json rot = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    rot.push_back({f.frame.rotation(i, 0), f.frame.rotation(i, 1), f.frame.rotation(i, 2)});
  const Eigen::Vector3d t = f.frame.translation;
  return {{"up_axis", f.frame.up_axis},
          {"up_reason", f.up_reason},
          {"units", f.frame.units},
          {"scale_to_m", f.frame.scale},
          {"rotation_to_working", rot},
          {"translation_to_working_m", {t.x(), t.y(), t.z()}},
          {"manhattan_deg", f.frame.manhattan_deg}};
}

// One part's line in parts.json: its file, points, bounds and core (the
// working-frame box it owns), station or storey.
nlohmann::json PartJson(const SplitPart& p) {
  nlohmann::json jp = {{"name", p.name},
                       {"file", p.name + ".ply"},
                       {"points", p.points},
                       {"min_working", Bound(p.min)},
                       {"max_working", Bound(p.max)},
                       {"core_min_working", Bound(p.core_min)},
                       {"core_max_working", Bound(p.core_max)}};
  if (p.station >= 0) jp["station"] = p.station;
  if (p.storey >= 0) {
    jp["storey"] = p.storey;
    jp["floor_z"] = p.floor_z;
    jp["ceiling_z"] = p.ceiling_z;
  }
  return jp;
}

// parts.json: the input, how it was split, the frame every part converts in
// and the parts.
nlohmann::json Manifest(const std::string& input, const pipeline::internal::Survey& survey,
                        const SplitOptions& o, const FrameResult& frame,
                        const std::vector<SplitPart>& parts) {
  nlohmann::json manifest;
  manifest["input"] = {{"path", input},
                       {"checksum", FileChecksum(input)},
                       {"points", survey.points},
                       {"sensor_origins", survey.header.sensor_origins.size()}};
  manifest["by"] = o.by;
  manifest["overlap_m"] = o.overlap_m;
  if (o.by == "tile") manifest["tile_m"] = o.tile_m;
  manifest["frame"] = FrameJson(frame);
  // Every part converts in the frame split found (one frame for merge).
  manifest["convert_flags"] = "--up " + frame.frame.up_axis + " --units " + frame.frame.units;
  nlohmann::json jparts = nlohmann::json::array(), levels = nlohmann::json::array();
  for (const SplitPart& p : parts) {
    jparts.push_back(PartJson(p));
    if (p.storey >= 0) levels.push_back(p.floor_z);
    LogInfo("split: " + p.name + ".ply: " + std::to_string(p.points) + " points");
  }
  manifest["parts"] = jparts;
  if (o.by == "storey") manifest["storey_elevations_working_z"] = levels;
  return manifest;
}

}  // namespace

nlohmann::json SplitFile(const std::string& input, const std::string& out_dir,
                         const SplitOptions& o, const ReadOptions& read, const FrameOptions& fo) {
  namespace fs = std::filesystem;
  using namespace pipeline::internal;
  o.Check();
  fo.Check();
  const size_t chunk = ChunkPoints(input, o);
  std::unique_ptr<PointStream> in = PointStream::Open(input, read);
  const Survey survey = SurveyPass(*in, chunk, fo, o.by == "tile");
  LogInfo("split: read " + std::to_string(survey.points) + " points" +
          (in->streamed() ? " (in chunks of " + std::to_string(chunk) + ")" : ""));
  for (const auto& w : survey.header.warnings) LogWarning("split: " + input + ": " + w);
  const FrameResult frame = DetectFrame(survey.frame_sample, fo, survey.frame_thinning);
  std::vector<SplitPart> parts;
  TileGrid grid;
  if (o.by == "storey") {
    parts = StoreyParts(HeightPass(*in, chunk, frame.frame, o.level_bin_m), o);
  } else {
    std::vector<Eigen::Vector3f> w(survey.plan_sample.size());
    for (size_t i = 0; i < w.size(); ++i)
      w[i] = frame.frame.ToWorking(survey.plan_sample[i].cast<double>() + survey.header.offset)
                 .cast<float>();
    grid = GridOf(w, o);
  }
  MakeDirectories(out_dir, "split");
  RemoveStaleTemporaries(out_dir);  // a killed earlier run's
  // The parts and parts.json are published together: an interrupted split
  // leaves none of them (only temporaries after a SIGKILL).
  AtomicFileGroup outputs;
  if (o.by == "station") {
    if (survey.header.sensor_origins.empty()) {
      throw Error("split", input,
                  "--by station needs sensor origins (a PLY with sensor_origin comments and a "
                  "station field, E57, PTX); this file has none");
    }
    parts.resize(survey.header.sensor_origins.size());
    for (size_t k = 0; k < parts.size(); ++k) parts[k].station = static_cast<int>(k);
  }
  WritePass(*in, chunk, frame.frame, o.by == "tile" ? &grid : nullptr, o.overlap_m, out_dir,
            &parts);
  const nlohmann::json manifest = Manifest(input, survey, o, frame, parts);
  WriteFileAtomically((fs::path(out_dir) / "parts.json").string(), "split",
                      [&](std::ostream& s) { s << manifest.dump(2) << "\n"; });
  outputs.Commit();
  return manifest;
}

}  // namespace scan2bim
