// A file read piecewise with pread, for the readers that stream (E57, PTX):
// unlike MappedFile, nothing beyond the caller's buffers stays resident.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace scan2bim::formats::internal {

class InputFile {
 public:
  // Throws Error("read", path, ...) for a missing file, a directory, a
  // non-regular or an empty file (the same messages as MappedFile).
  explicit InputFile(const std::string& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // Reads up to n bytes at offset; returns the count (less only at the end).
  size_t ReadAt(uint64_t offset, size_t n, uint8_t* out) const;
  uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

}  // namespace scan2bim::formats::internal
