// Memory budgets: split's read chunk from --max-memory, and convert's
// refusal before work starts when the input will not fit.
#include <algorithm>
#include <cstdio>

#include "internal/split.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/point_stream.h"

namespace scan2bim {
namespace {

// Peak RSS of `convert` (main at cf0bd50, /usr/bin/time) on the simulated
// two-storey scene: PLY with origins 565 MB at 3.9M points, 1263 MB at
// 15.7M (~350 MB + 62 B/point); bare x y z 521 MB and 990 MB (~380 MB + 42
// B/point). Rounded up by ~15% (busier scenes keep more planes).
constexpr double kConvertFixedBytes = 400.0 * (1 << 20);
constexpr double kConvertBytesPerPoint = 70;
constexpr double kConvertBytesPerPointNoOrigins = 50;

// split: the fixed part (binary, frame and plan samples, histogram) and the
// bytes per point of a read chunk (decoded chunk, its mapped file pages,
// working positions, rows per part, write buffers). Measured peak RSS on a
// simulated PLY (x y z + 4 int fields, origins), --by tile: 60 MB at 187k
// points a chunk, 113 MB at 474k, 197 MB at 1M: ~25 MB + ~170 B a chunk
// point; rounded up for richer records (normals, colours).
constexpr double kSplitFixedBytes = 48.0 * (1 << 20);
constexpr double kSplitBytesPerChunkPoint = 200;
constexpr size_t kDefaultChunkPoints = size_t{1} << 20;
constexpr size_t kMinChunkPoints = size_t{1} << 14;  // smaller chunks only add per-chunk overhead

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

std::string Gb(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f GB", bytes / kGiB);
  return buf;
}

}  // namespace

void CheckConvertMemory(const std::string& input, const ReadOptions& read, double max_gb) {
  if (!(max_gb > 0)) return;
  const CloudSize size = PeekCloudSize(input, read);
  const double per_point = size.origins ? kConvertBytesPerPoint : kConvertBytesPerPointNoOrigins;
  const double need = kConvertFixedBytes + per_point * static_cast<double>(size.points);
  if (need <= max_gb * kGiB) return;
  throw Error("convert", input,
              "needs about " + Gb(need) + " for " + std::to_string(size.points) + " points (" +
                  (size.exact ? "the header's count" : "estimated from the file size") + "; " +
                  Gb(kConvertFixedBytes) + " + " + std::to_string(static_cast<int>(per_point)) +
                  " bytes/point" + (size.origins ? "" : " without sensor origins") +
                  "), over --max-memory-gb " + Gb(max_gb * kGiB) +
                  "; cut it into parts first: scan2bim split " + input +
                  " -o PARTS --by storey (or --by tile), then convert each part");
}

size_t SplitChunkPoints(double max_memory_gb) {
  if (!(max_memory_gb > 0)) return kDefaultChunkPoints;
  const double limit = max_memory_gb * kGiB;
  const double room = (limit - kSplitFixedBytes) / kSplitBytesPerChunkPoint;
  if (room < static_cast<double>(kMinChunkPoints)) {
    throw Error("split", "",
                "--max-memory-gb " + Gb(limit) +
                    " is below what split needs at the smallest "
                    "chunk (" +
                    Gb(SplitMemoryGb(kMinChunkPoints) * kGiB) + ")");
  }
  return std::min(kDefaultChunkPoints, static_cast<size_t>(room));
}

double SplitMemoryGb(size_t chunk_points) {
  return (kSplitFixedBytes + kSplitBytesPerChunkPoint * static_cast<double>(chunk_points)) / kGiB;
}

namespace pipeline::internal {

size_t ChunkPoints(const std::string& input, const SplitOptions& o) {
  try {
    return SplitChunkPoints(o.max_memory_gb);
  } catch (const Error& e) {
    throw Error("split", input, e.cause());
  }
}

}  // namespace pipeline::internal
}  // namespace scan2bim
