// split's streaming passes: survey (count + samples), heights, write.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "internal/split.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/write_ply.h"

namespace scan2bim::pipeline::internal {

constexpr size_t kPlanSample = 1000000;  // points sampled for the tile grid (as TileParts did)

void StrideSample::Add(uint64_t i, const Eigen::Vector3f& p, const int32_t* origin) {
  if (i % stride != 0) return;
  points.push_back(p);
  if (origin) origin_index.push_back(*origin);
  if (cap == 0 || points.size() < 2 * cap) return;
  // Keep the points at multiples of the doubled stride: the even entries.
  for (size_t k = 0; 2 * k < points.size(); ++k) {
    points[k] = points[2 * k];
    if (!origin_index.empty()) origin_index[k] = origin_index[2 * k];
  }
  points.resize((points.size() + 1) / 2);
  if (!origin_index.empty()) origin_index.resize(points.size());
  stride *= 2;
}

namespace {

// Every n/target-th point for n records (the stride of the whole-cloud code,
// so the same sample when no record is dropped), else adaptive.
StrideSample SampleFor(uint64_t declared, size_t target) {
  StrideSample s;
  if (declared > 0) {
    s.stride = std::max<size_t>(1, static_cast<size_t>(declared / target));
  } else {
    s.cap = target;
  }
  return s;
}

}  // namespace

Survey SurveyPass(PointStream& in, size_t chunk, const FrameOptions& fo, bool tiles) {
  Survey out;
  in.Rewind();
  const uint64_t records = in.CountRecords();
  StrideSample frame = SampleFor(records, static_cast<size_t>(fo.sample_points));
  StrideSample plan = SampleFor(records, kPlanSample);
  PointCloud c;
  uint64_t i = 0;
  while (in.Next(chunk, &c)) {
    const bool origins = !c.origin_index.empty();
    for (size_t k = 0; k < c.size(); ++k, ++i) {
      frame.Add(i, c.points[k], origins ? &c.origin_index[k] : nullptr);
      if (tiles) plan.Add(i, c.points[k], nullptr);
    }
  }
  out.points = static_cast<size_t>(i);
  out.header = in.header();
  FinishStream(in, out.points, &out.header);  // throws when no point was kept
  // The whole-cloud code sampled every (points / target)-th point; NaN drops,
  // blank or comment lines make the record count differ: then the sample is
  // as dense but not quite the same points.
  PointCloud& s = out.frame_sample;
  s.points = std::move(frame.points);
  s.origin_index = std::move(frame.origin_index);
  s.sensor_origins = out.header.sensor_origins;
  s.offset = out.header.offset;
  s.organized_width = out.header.organized_width;
  s.organized_height = out.header.organized_height;
  s.source_path = in.path();
  s.format = out.header.format;
  out.frame_thinning = frame.stride;
  out.plan_sample = std::move(plan.points);
  return out;
}

HeightHistogram HeightPass(PointStream& in, size_t chunk, const Frame& frame, double bin_m) {
  HeightHistogram h(bin_m);
  PointCloud c;
  in.Rewind();
  while (in.Next(chunk, &c)) {
    for (const auto& p : c.points)
      h.Add(static_cast<float>(frame.ToWorking(p.cast<double>() + c.offset).z()));
  }
  return h;
}

namespace {

// One point of `chunk` with the stream's origins: the layout of every part file.
PointCloud Layout(const PointCloud& chunk, const PointCloud& header) {
  PointCloud l;
  l.offset = chunk.offset;
  l.sensor_origins = header.sensor_origins;  // indices into them stay valid
  l.points.assign(1, chunk.points[0]);
  if (chunk.has_normals()) l.normals.assign(1, chunk.normals[0]);
  if (chunk.has_colors()) l.colors.assign(1, chunk.colors[0]);
  if (!chunk.intensity.empty()) l.intensity.assign(1, chunk.intensity[0]);
  if (!chunk.origin_index.empty()) l.origin_index.assign(1, chunk.origin_index[0]);
  for (const auto& [name, v] : chunk.int_fields) l.int_fields[name].assign(1, v[0]);
  return l;
}

// The parts (or tiles) a writer per slot, created at the slot's first point.
class PartWriters {
 public:
  PartWriters(std::string dir, size_t slots) : dir_(std::move(dir)), w_(slots), rows_(slots) {}
  std::vector<uint32_t>& rows(size_t k) { return rows_[k]; }
  void Flush(const PointCloud& chunk, const PointCloud& header) {
    for (size_t k = 0; k < w_.size(); ++k) {
      if (rows_[k].empty()) continue;
      if (!w_[k]) {
        const std::string path =
            (std::filesystem::path(dir_) / ("slot_" + std::to_string(k))).string();
        w_[k] = std::make_unique<PlyChunkWriter>(path, Layout(chunk, header));
      }
      w_[k]->Append(chunk, rows_[k]);
      rows_[k].clear();
    }
  }
  size_t size(size_t k) const { return w_[k] ? w_[k]->size() : 0; }
  void Finish(size_t k, const std::string& name) {
    w_[k]->Finish((std::filesystem::path(dir_) / (name + ".ply")).string());
  }

 private:
  std::string dir_;
  std::vector<std::unique_ptr<PlyChunkWriter>> w_;
  std::vector<std::vector<uint32_t>> rows_;
};

}  // namespace

namespace {

// The tiles whose box (with the overlap) may hold p: the owner's row and
// column +-(overlap / tile + 1), clamped; Inside() decides.
void Candidates(const TileGrid& g, double overlap_m, const Eigen::Vector3f& p, int lo[2],
                int hi[2]) {
  const int n[2] = {g.nx, g.ny};
  for (int a = 0; a < 2; ++a) {
    const double u = (p[a] - g.min[a]) / g.tile_m, r = overlap_m / g.tile_m;
    lo[a] = static_cast<int>(std::clamp(std::floor(u - r) - 1, 0.0, double(n[a] - 1)));
    hi[a] = static_cast<int>(std::clamp(std::floor(u + r) + 1, 0.0, double(n[a] - 1)));
  }
}

}  // namespace

void WritePass(PointStream& in, size_t chunk, const Frame& frame, const TileGrid* grid,
               double overlap_m, const std::string& out_dir, std::vector<SplitPart>* parts) {
  std::vector<SplitPart> boxes;  // storeys: the parts; tiles: every tile with its overlap
  if (grid) {
    for (int j = 0; j < grid->ny; ++j)
      for (int i = 0; i < grid->nx; ++i) boxes.push_back(grid->Part(i, j, overlap_m));
  } else {
    boxes = *parts;
  }
  // Stations: every part's box is unbounded, the point's origin decides.
  const bool stations = !grid && !boxes.empty() && boxes[0].station >= 0;
  std::vector<size_t> owned(boxes.size(), 0);
  PartWriters out(out_dir, boxes.size());
  PointCloud c, layout;
  std::vector<Eigen::Vector3f> w;
  in.Rewind();
  while (in.Next(chunk, &c)) {
    w.resize(c.size());
    for (size_t k = 0; k < c.size(); ++k)
      w[k] = frame.ToWorking(c.points[k].cast<double>() + c.offset).cast<float>();
    for (size_t k = 0; k < c.size(); ++k) {
      if (stations) {
        const int32_t o = c.origin_index.empty() ? 0 : c.origin_index[k];
        if (o >= 0 && static_cast<size_t>(o) < boxes.size())
          out.rows(static_cast<size_t>(o)).push_back(static_cast<uint32_t>(k));
        continue;
      }
      if (!grid) {
        for (size_t p = 0; p < boxes.size(); ++p)
          if (Inside(boxes[p], w[k])) out.rows(p).push_back(static_cast<uint32_t>(k));
        continue;
      }
      ++owned[grid->Owner(w[k])];
      int lo[2], hi[2];
      Candidates(*grid, overlap_m, w[k], lo, hi);
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const size_t t = static_cast<size_t>(j) * grid->nx + i;
          if (Inside(boxes[t], w[k])) out.rows(t).push_back(static_cast<uint32_t>(k));
        }
    }
    out.Flush(c, in.header());
  }
  std::vector<SplitPart> written;
  for (size_t t = 0, k = 0; t < boxes.size(); ++t) {
    if (grid && owned[t] == 0) continue;  // nothing owned: no part (its overlap file dropped)
    if (stations && out.size(t) == 0) continue;  // an origin no point was scanned from
    SplitPart p = boxes[t];
    p.name = PartName(k++);
    p.points = out.size(t);
    if (p.points > 0) {
      out.Finish(t, p.name);
    } else {  // a storey part no point reached
      PointCloud empty;
      empty.offset = in.header().offset;
      empty.sensor_origins = in.header().sensor_origins;
      WritePointCloudPly((std::filesystem::path(out_dir) / (p.name + ".ply")).string(), empty);
    }
    written.push_back(p);
  }
  *parts = std::move(written);
}

}  // namespace scan2bim::pipeline::internal
