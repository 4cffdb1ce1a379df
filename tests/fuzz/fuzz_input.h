// Shared by the libFuzzer harnesses: the readers take file names, so each
// input goes through one per-process file with the extension the reader wants.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace scan2bim::fuzz {

inline const std::string& InputPath(const char* extension) {
  static const std::string path =
      "/tmp/scan2bim_fuzz_" + std::to_string(getpid()) + "." + extension;
  return path;
}

// False when the file cannot be written (the input is then skipped).
inline bool WriteInput(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

}  // namespace scan2bim::fuzz
