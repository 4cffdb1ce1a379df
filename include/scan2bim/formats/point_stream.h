// Reading a point cloud in chunks of bounded size, for inputs bigger than
// memory (split). PLY (ASCII and binary), XYZ/PTS/TXT/CSV/ASC and LAS are
// parsed chunk by chunk by the same parsers as ReadPointCloud; PCD, E57 and
// PTX are read whole and handed out in chunks (streamed() is false).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "scan2bim/core/point_cloud.h"
#include "scan2bim/formats/read_cloud.h"

namespace scan2bim {

class PointStream {
 public:
  // Opens `path` (the format chosen as ReadPointCloud chooses it) and reads
  // its header. Throws Error("read", path, cause).
  static std::unique_ptr<PointStream> Open(const std::string& path,
                                           const ReadOptions& options = {});
  virtual ~PointStream() = default;

  // Replaces *chunk by the next points, from at most max_records records of
  // the file (NaN/Inf points dropped, so a chunk may be empty); every chunk
  // has the same attributes and the header's offset. False at the end.
  // Decisions that need the data (the offset of double PLY coordinates
  // without an offset comment, the colour scale of wide integer colours,
  // PLY `station` as origin index, which text columns are integers, LAS
  // colour depth) are taken on the first chunk.
  virtual bool Next(size_t max_records, PointCloud* chunk) = 0;
  // Back to the first record, for another pass (the same chunks again).
  virtual void Rewind() = 0;

  // Format, fields, offset, sensor origins, warnings and the NaN drop count:
  // the offset and origins are final after the first Next, the warnings and
  // counts after the last (then with ReadPointCloud's end-of-file warnings).
  virtual const PointCloud& header() const = 0;
  // Records the header declares (PLY, LAS, a PTS count line), else 0.
  virtual uint64_t declared_points() const = 0;
  // declared_points(), or (text without a count line) the data lines
  // counted, blank and comment lines included: one quick pass (memchr).
  virtual uint64_t CountRecords() = 0;
  // declared_points(), or a guess from the file size (text).
  virtual uint64_t estimated_points() const = 0;
  // False when the format is read whole (PCD, E57, PTX).
  virtual bool streamed() const = 0;
  const std::string& path() const { return path_; }

 protected:
  std::string path_;
};

// What a memory estimate needs, without reading the points: the declared
// point count (PLY, LAS, PTS), a guess from the line length (text) or from
// the file size (PCD, E57, PTX: 16 bytes a point), and whether the file
// carries sensor origins.
struct CloudSize {
  uint64_t points = 0;
  bool exact = false;  // declared by the header
  bool origins = false;
};
CloudSize PeekCloudSize(const std::string& path, const ReadOptions& options = {});

// After the last chunk: ReadPointCloud's end-of-file warnings (the NaN drop
// count) added to `header`; throws Error("read", path, ...) when no point was
// kept, as ReadPointCloud does.
void FinishStream(const PointStream& stream, size_t points_kept, PointCloud* header);

}  // namespace scan2bim
