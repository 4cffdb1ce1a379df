// PointStream: the chunked parsers over a lazily mapped file, or a whole read
// handed out in chunks for the formats without a chunked parser.
#include "scan2bim/formats/point_stream.h"

#include <algorithm>
#include <filesystem>

#include "internal/columns.h"
#include "internal/readers.h"
#include "scan2bim/core/error.h"

namespace scan2bim {
namespace {

using formats::internal::ChunkReader;
using formats::internal::MappedFile;

class ChunkedStream : public PointStream {
 public:
  ChunkedStream(const std::string& path, const std::string& ext, const ReadOptions& o)
      : file_(path, MappedFile::Access::kStream), ext_(ext) {
    path_ = path;
    format_ = formats::internal::MappedFormat(file_, ext, o, &warning_);
    if (!warning_.empty() && format_ == "xyz" && (ext == "ply" || ext == "las"))
      ProbeText();
    else
      Rewind();
  }
  void Rewind() override {
    file_.Restart();
    if (format_ == "ply") {
      reader_ = formats::internal::OpenPlyChunks(file_);
    } else if (format_ == "las") {
      reader_ = formats::internal::OpenLasChunks(file_);
    } else {
      reader_ = formats::internal::OpenTextChunks(file_, format_);
    }
  }
  bool Next(size_t max_records, PointCloud* chunk) override {
    const bool more = reader_->Next(std::max<size_t>(1, max_records), chunk);
    header_ = reader_->meta();  // metadata only: no points
    if (!more && !warning_.empty()) header_.warnings.push_back(warning_);
    return more;
  }
  const PointCloud& header() const override { return header_; }
  uint64_t declared_points() const override { return reader_->declared(); }
  uint64_t estimated_points() const override { return reader_->estimated(); }
  uint64_t CountRecords() override { return reader_->CountRecords(); }
  bool streamed() const override { return true; }

 private:
  // As ReadPointCloud: text in a .ply/.las file that fails as text from its
  // first lines is most likely a broken header; its own reader says why.
  void ProbeText() {
    try {
      Rewind();
      PointCloud first;
      reader_->Next(1024, &first);
    } catch (const Error& as_text) {
      std::string cause;
      try {
        file_.Restart();
        if (ext_ == "ply") formats::internal::OpenPlyChunks(file_);
        if (ext_ == "las") formats::internal::OpenLasChunks(file_);
      } catch (const Error& e) {
        cause = e.cause();
      }
      if (cause.empty()) throw;
      throw Error("read", path_, cause + " (read as text instead: " + as_text.cause() + ")");
    }
    Rewind();
  }

  MappedFile file_;
  std::string ext_, format_;
  std::unique_ptr<ChunkReader> reader_;
  std::string warning_;  // the extension contradicts the content
  PointCloud header_;
};

// PCD, E57, PTX: ReadPointCloud, then slices of it.
class WholeStream : public PointStream {
 public:
  WholeStream(const std::string& path, const ReadOptions& o) : cloud_(ReadPointCloud(path, o)) {
    path_ = path;
    header_ = cloud_;
    header_.points.clear();
    header_.normals.clear();
    header_.colors.clear();
    header_.intensity.clear();
    header_.int_fields.clear();
    header_.origin_index.clear();
    header_.warnings.push_back(header_.format +
                               " is read whole (no chunked reader): memory grows with the file");
    header_.dropped_nonfinite = 0;  // FinishStream adds the drop warning again otherwise
  }
  bool Next(size_t max_records, PointCloud* chunk) override {
    const size_t n = cloud_.size();
    if (next_ >= n) return false;
    const size_t a = next_, b = std::min(n, a + std::max<size_t>(1, max_records));
    auto slice = [&](const auto& v, auto* out) {
      if (v.empty()) return out->clear();
      out->assign(v.begin() + a, v.begin() + b);
    };
    slice(cloud_.points, &chunk->points);
    slice(cloud_.normals, &chunk->normals);
    slice(cloud_.colors, &chunk->colors);
    slice(cloud_.intensity, &chunk->intensity);
    slice(cloud_.origin_index, &chunk->origin_index);
    chunk->int_fields.clear();
    for (const auto& [name, v] : cloud_.int_fields) slice(v, &chunk->int_fields[name]);
    chunk->offset = cloud_.offset;
    chunk->warnings.clear();
    chunk->dropped_nonfinite = 0;
    next_ = b;
    return true;
  }
  void Rewind() override { next_ = 0; }
  const PointCloud& header() const override { return header_; }
  uint64_t declared_points() const override { return cloud_.size(); }
  uint64_t estimated_points() const override { return cloud_.size(); }
  uint64_t CountRecords() override { return cloud_.size(); }
  bool streamed() const override { return false; }

 private:
  PointCloud cloud_;
  PointCloud header_;
  size_t next_ = 0;
};

}  // namespace

std::unique_ptr<PointStream> PointStream::Open(const std::string& path, const ReadOptions& o) {
  o.Check();
  std::string ext;
  const std::string unmapped = formats::internal::UnmappedFormat(path, o, &ext);
  if (!unmapped.empty()) return std::make_unique<WholeStream>(path, o);
  {
    // PCD has no chunked parser: whole read.
    std::string w;
    MappedFile probe(path, MappedFile::Access::kStream);
    if (formats::internal::MappedFormat(probe, ext, o, &w) == "pcd")
      return std::make_unique<WholeStream>(path, o);
  }
  return std::make_unique<ChunkedStream>(path, ext, o);
}

CloudSize PeekCloudSize(const std::string& path, const ReadOptions& o) {
  o.Check();
  std::string ext, w;
  CloudSize out;
  const std::string unmapped = formats::internal::UnmappedFormat(path, o, &ext);
  const bool whole = !unmapped.empty() || [&] {
    MappedFile probe(path, MappedFile::Access::kStream);
    return formats::internal::MappedFormat(probe, ext, o, &w) == "pcd";
  }();
  if (whole) {
    constexpr uint64_t kBytesPerPoint = 16;  // float xyz + a little: an upper guess of the count
    out.points = std::filesystem::file_size(path) / kBytesPerPoint;
    out.origins = unmapped == "e57" || unmapped == "ptx";  // scan poses
    return out;
  }
  ChunkedStream s(path, ext, o);
  PointCloud one;
  s.Next(1, &one);  // the offset and origins are known after the first record
  out.points = s.estimated_points();
  out.exact = s.declared_points() > 0;
  out.origins = !s.header().sensor_origins.empty();
  return out;
}

void FinishStream(const PointStream& stream, size_t points_kept, PointCloud* header) {
  PointCloud probe;
  probe.dropped_nonfinite = header->dropped_nonfinite;
  if (points_kept > 0) probe.points.resize(1);  // FinishCloud only asks whether any was kept
  formats::internal::FinishCloud(stream.path(), &probe);
  for (auto& w : probe.warnings) header->warnings.push_back(std::move(w));
  header->source_path = stream.path();
}

}  // namespace scan2bim
