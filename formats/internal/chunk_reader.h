// One format's parser read in chunks: the constructor reads the header, each
// Next() the next records. Decisions that look at the data (the offset of
// double coordinates, the colour scale, `station` as origin index, which text
// columns are integers) are taken on the first chunk; a whole-file read is a
// single chunk, so it decides on the whole file exactly as before.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "scan2bim/core/point_cloud.h"

namespace scan2bim::formats::internal {

constexpr size_t kWholeFile = std::numeric_limits<size_t>::max();

class ChunkReader {
 public:
  virtual ~ChunkReader() = default;
  // Replaces chunk's points and attributes by those of the next up to
  // max_records records (finite points only; chunk->offset set). Returns
  // false, leaving chunk empty, when no record is left. Throws
  // Error("read", path, cause) on bad data, as the whole-file readers do.
  virtual bool Next(size_t max_records, PointCloud* chunk) = 0;

  // Format, fields, offset, sensor origins and the warnings and drop count
  // so far (complete after the last chunk; the offset after the first).
  const PointCloud& meta() const { return meta_; }
  // Records the header declares (PLY, LAS, a PTS count line); 0 when unknown.
  uint64_t declared() const { return declared_; }
  // The declared count, or (text without a count line) the data lines
  // counted from the first one, blank and comment lines included: one quick
  // pass over the file.
  virtual uint64_t CountRecords() { return declared_; }
  // A guess of the records when none is declared (text: from line lengths).
  uint64_t estimated() const { return declared_ ? declared_ : estimated_; }

 protected:
  // Clears chunk's points and attributes before a chunk is decoded into it.
  static void ResetChunk(PointCloud* chunk);
  // Moves the chunk's warnings and drop count into meta_, sets its offset.
  void AfterChunk(PointCloud* chunk);

  PointCloud meta_;
  uint64_t declared_ = 0;
  uint64_t estimated_ = 0;
};

// A whole-file read: one chunk of every record, finished by FinishCloud.
PointCloud ReadWhole(ChunkReader& reader, const std::string& path);

}  // namespace scan2bim::formats::internal
