// A whole input file mapped read-only into memory, so readers can parse it
// in bulk without iostream calls.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace scan2bim::formats::internal {

class MappedFile {
 public:
  // Throws Error("read", path, ...) for a missing file, a directory, an
  // empty file or an I/O failure.
  // kWhole maps and reads every page up front (whole-file readers); kStream
  // maps lazily and lets Release() drop the pages a chunked reader is done
  // with, so resident memory stays at a chunk's worth of file.
  enum class Access { kWhole, kStream };
  explicit MappedFile(const std::string& path, Access access = Access::kWhole);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  const uint8_t* data() const { return data_; }
  size_t size() const { return size_; }
  const char* chars() const { return reinterpret_cast<const char*>(data_); }
  std::string_view view() const { return {chars(), size_}; }
  const std::string& path() const { return path_; }
  // kStream: drops the mapped pages wholly before byte `upto` (they refault
  // from the file if touched again). No-op for kWhole.
  void Release(size_t upto) const;
  // kStream: a new pass from the start (Release drops from byte 0 again).
  void Restart() const { released_ = 0; }

 private:
  std::string path_;
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
  bool stream_ = false;
  mutable size_t released_ = 0;  // bytes [0, released_) dropped
};

}  // namespace scan2bim::formats::internal
