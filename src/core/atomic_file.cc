#include "scan2bim/core/atomic_file.h"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "scan2bim/core/error.h"

namespace scan2bim {
namespace {

// Temporaries in flight, for the signal handler: fixed slots, because a
// handler may not allocate or lock. A write that finds no free slot still
// works; only its cleanup on a signal is lost. A split holds up to two per
// part until it publishes (a part's records and its file): 1024 slots (4 MB,
// untouched until used) cover 512 parts.
constexpr int kSlots = 1024;
constexpr size_t kPathMax = 4096;
struct Slot {
  std::atomic<bool> claimed{false};  // owned by a write
  std::atomic<bool> ready{false};    // path complete: the handler may unlink it
  char path[kPathMax];
};
Slot g_slots[kSlots];

int Track(const std::string& tmp) {
  if (tmp.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slots[i].claimed.compare_exchange_strong(expected, true)) {
      std::memcpy(g_slots[i].path, tmp.c_str(), tmp.size() + 1);
      g_slots[i].ready.store(true);
      return i;
    }
  }
  return -1;
}

void Untrack(int slot) {
  if (slot < 0) return;
  g_slots[slot].ready.store(false);
  g_slots[slot].claimed.store(false);
}

void OnStopSignal(int sig) {
  for (Slot& s : g_slots)
    if (s.ready.load()) unlink(s.path);
  signal(sig, SIG_DFL);
  raise(sig);
}

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

thread_local AtomicFileGroup* t_group = nullptr;

std::string TemporaryName(const std::string& path) {
  static std::atomic<int> counter{0};
  return path + ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
}

}  // namespace

void RemoveTemporariesOnSignals() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  for (int sig : kStopSignals) sigaction(sig, &sa, nullptr);
}

void WriteFileAtomically(const std::string& path, const std::string& stage,
                         const std::function<void(std::ostream&)>& write) {
  const std::string tmp = TemporaryName(path);
  const int slot = Track(tmp);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out)
        throw Error(stage, path, std::string("cannot create file: ") + std::strerror(errno));
      write(out);
      out.flush();
      if (!out) throw Error(stage, path, "write failed (disk full?)");
    }
    if (t_group) {
      t_group->files_.emplace_back(tmp, path);
      t_group->stage_ = stage;
      if (slot >= 0) t_group->slots_.push_back(slot);
      return;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw Error(stage, path, std::string("cannot rename into place: ") + std::strerror(errno));
  } catch (...) {
    std::remove(tmp.c_str());
    Untrack(slot);
    throw;
  }
  Untrack(slot);
}

AtomicFileGroup::AtomicFileGroup() : outer_(t_group) { t_group = this; }

AtomicFileGroup::~AtomicFileGroup() {
  for (const auto& f : files_) std::remove(f.first.c_str());
  for (int s : slots_) Untrack(s);
  t_group = outer_;
}

void AtomicFileGroup::Commit() {
  if (outer_) {  // published with the outer group
    outer_->files_.insert(outer_->files_.end(), files_.begin(), files_.end());
    outer_->slots_.insert(outer_->slots_.end(), slots_.begin(), slots_.end());
    outer_->stage_ = stage_;
    files_.clear();
    slots_.clear();
    return;
  }
  // Held back, a stop signal arrives after the last rename.
  sigset_t block, old;
  sigemptyset(&block);
  for (int sig : kStopSignals) sigaddset(&block, sig);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  std::string failed, why;
  for (const auto& [tmp, target] : files_) {
    if (failed.empty() && std::rename(tmp.c_str(), target.c_str()) != 0) {
      failed = target;
      why = std::strerror(errno);
    }
    if (!failed.empty()) std::remove(tmp.c_str());
  }
  files_.clear();
  for (int s : slots_) Untrack(s);
  slots_.clear();
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (!failed.empty()) throw Error(stage_, failed, "cannot rename into place: " + why);
}

ScratchFile::ScratchFile(const std::string& path) : path_(TemporaryName(path)) {
  slot_ = Track(path_);
}

ScratchFile::~ScratchFile() {
  std::remove(path_.c_str());
  Untrack(slot_);
}

namespace {

// The pid in a temporary's name `<target>.tmp.<pid>.<n>`, or -1 when `name`
// is not one (a pid has at most 7 digits on Linux; 9 are read).
pid_t TemporaryOwner(const std::string& name) {
  const size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0) return -1;
  const size_t begin = at + 5, dot = name.find('.', begin);
  auto digits = [&](size_t b, size_t e) {
    return e > b && name.find_first_not_of("0123456789", b) >= e;
  };
  if (dot == std::string::npos || dot - begin > 9 || !digits(begin, dot) ||
      !digits(dot + 1, name.size()))
    return -1;
  return static_cast<pid_t>(std::stol(name.substr(begin, dot - begin)));
}

}  // namespace

int RemoveStaleTemporaries(const std::string& dir) {
  int removed = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const pid_t pid = TemporaryOwner(e.path().filename().string());
    // Kept: not a temporary, ours, a live process's, or one we may not signal.
    if (pid <= 0 || pid == getpid() || kill(pid, 0) == 0 || errno != ESRCH) continue;
    if (std::filesystem::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

void MakeDirectories(const std::string& path, const std::string& stage) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw Error(stage, path, "cannot create directory: " + ec.message());
}

bool SameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (stat(a.c_str(), &sa) != 0 || stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace scan2bim
