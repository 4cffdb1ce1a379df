// Shared by the libFuzzer harnesses: the readers take file names, so each
// input goes through one per-process file with the extension the reader wants.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace scan2bim::fuzz {

// The file is removed when the fuzzer exits normally (after -max_total_time
// or -runs); a crash leaves it beside libFuzzer's own crash-* copy.
inline const std::string& InputPath(const char* extension) {
  struct RemovedAtExit {
    std::string path;
    ~RemovedAtExit() { std::remove(path.c_str()); }
  };
  static const RemovedAtExit file{"/tmp/scan2bim_fuzz_" + std::to_string(getpid()) + "." +
                                  extension};
  return file.path;
}

// False when the file cannot be written (the input is then skipped).
inline bool WriteInput(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

}  // namespace scan2bim::fuzz
