#include "internal/chunk_reader.h"

#include "internal/columns.h"

namespace scan2bim::formats::internal {

void ChunkReader::ResetChunk(PointCloud* c) {
  c->points.clear();
  c->normals.clear();
  c->colors.clear();
  c->intensity.clear();
  c->int_fields.clear();
  c->origin_index.clear();
  c->warnings.clear();
  c->dropped_nonfinite = 0;
}

void ChunkReader::AfterChunk(PointCloud* c) {
  for (auto& w : c->warnings) meta_.warnings.push_back(std::move(w));
  c->warnings.clear();
  meta_.dropped_nonfinite += c->dropped_nonfinite;
  c->dropped_nonfinite = 0;
  c->offset = meta_.offset;
}

PointCloud ReadWhole(ChunkReader& reader, const std::string& path) {
  PointCloud cloud;
  reader.Next(kWholeFile, &cloud);
  const PointCloud& m = reader.meta();
  cloud.offset = m.offset;
  cloud.format = m.format;
  cloud.fields = m.fields;
  cloud.sensor_origins = m.sensor_origins;
  cloud.organized_width = m.organized_width;
  cloud.organized_height = m.organized_height;
  cloud.scans = m.scans;
  cloud.warnings = m.warnings;
  cloud.dropped_nonfinite = m.dropped_nonfinite;
  FinishCloud(path, &cloud);
  return cloud;
}

}  // namespace scan2bim::formats::internal
