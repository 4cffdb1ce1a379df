#include "internal/mapped_file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the readers assume a little-endian host");

MappedFile::MappedFile(const std::string& path, Access access)
    : path_(path), stream_(access == Access::kStream) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error("read", path, std::string("cannot open file: ") + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    int e = errno;
    ::close(fd);
    throw Error("read", path, std::string("cannot stat file: ") + std::strerror(e));
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw Error("read", path, "is a directory, not a point cloud file");
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error("read", path, "is not a regular file");
  }
  if (st.st_size == 0) {
    ::close(fd);
    throw Error("read", path, "file is empty");
  }
  size_ = static_cast<size_t>(st.st_size);
  const int flags = MAP_PRIVATE | (stream_ ? 0 : MAP_POPULATE);
  void* p = ::mmap(nullptr, size_, PROT_READ, flags, fd, 0);
  int e = errno;
  ::close(fd);
  if (p == MAP_FAILED)
    throw Error("read", path, std::string("cannot map file: ") + std::strerror(e));
  ::madvise(p, size_, MADV_SEQUENTIAL);
  data_ = static_cast<const uint8_t*>(p);
}

void MappedFile::Release(size_t upto) const {
  if (!stream_) return;
  const size_t page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
  const size_t end = std::min(upto, size_) / page * page;
  if (end <= released_) return;
  ::madvise(const_cast<uint8_t*>(data_) + released_, end - released_, MADV_DONTNEED);
  released_ = end;
}

MappedFile::~MappedFile() {
  if (data_) ::munmap(const_cast<uint8_t*>(data_), size_);
}

}  // namespace scan2bim::formats::internal
