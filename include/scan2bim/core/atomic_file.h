// Atomic output files: written under a temporary name in the target's
// directory and renamed into place, so no reader ever sees half a file.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace scan2bim {

// Calls write(stream) on a temporary file beside `path`, then renames it to
// `path` (or, inside an AtomicFileGroup, leaves the rename to its Commit). On
// any failure the temporary is removed and Error(stage, path, ...) is thrown.
void WriteFileAtomically(const std::string& path, const std::string& stage,
                         const std::function<void(std::ostream&)>& write);

// The files one command writes, published together: while a group lives, the
// atomic writes of its thread stay under their temporary names; Commit()
// renames them all with SIGINT, SIGTERM and SIGHUP held back, so an
// interrupted command leaves every new output or none. A group destroyed
// uncommitted (an error) removes its temporaries. A group created while
// another lives on the thread hands its files to that outer group on Commit
// (a command adding a file to what WriteOutputs writes publishes them together).
class AtomicFileGroup {
 public:
  AtomicFileGroup();
  ~AtomicFileGroup();
  AtomicFileGroup(const AtomicFileGroup&) = delete;
  AtomicFileGroup& operator=(const AtomicFileGroup&) = delete;
  void Commit();

 private:
  friend void WriteFileAtomically(const std::string&, const std::string&,
                                  const std::function<void(std::ostream&)>&);
  std::string stage_;
  std::vector<std::pair<std::string, std::string>> files_;  // temporary, target
  std::vector<int> slots_;                                  // signal-handler entries
  AtomicFileGroup* outer_;
};

// A scratch file beside `path` (a part's records before its header is known),
// named like a temporary (`<path>.tmp.<pid>.<n>`) so that nothing takes it for
// an output: removed by the destructor, by a stop signal and, after a SIGKILL,
// by the next RemoveStaleTemporaries in its directory.
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& path);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int slot_;
};

// Makes SIGINT, SIGTERM and SIGHUP remove the temporary files being written
// before the process dies of the signal (the CLI installs it once). SIGKILL
// cannot be caught: its leftovers are named `<target>.tmp.<pid>.<n>`.
void RemoveTemporariesOnSignals();

// Removes the temporaries (`<target>.tmp.<pid>.<n>`) that processes no longer
// running left in `dir`, as a SIGKILL does; a live process's are kept.
// Returns how many were removed.
int RemoveStaleTemporaries(const std::string& dir);

// Creates a directory and its parents; throws Error on failure.
void MakeDirectories(const std::string& path, const std::string& stage);

// True when a and b name the same existing file (same device and inode).
bool SameFile(const std::string& a, const std::string& b);

}  // namespace scan2bim
