#include "scan2bim/batch/results.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scan2bim/core/error.h"
#include "scan2bim/version.h"

namespace scan2bim::batch {
namespace fs = std::filesystem;
namespace {

constexpr const char* kTempMarker = ".s2b-tmp.";
constexpr double kForeignTempMaxAgeS = 24 * 3600.0;

std::string HostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "localhost";
  std::string h = buf;
  for (char& c : h)
    if (c == '/' || c == '.') c = '_';  // the name is split at dots
  return h;
}

bool ProcessAlive(long pid) {
  return pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

// Parses ".<name>.s2b-tmp.<host>.<pid>.<n>[.old]" into host and pid.
bool ParseTempName(const std::string& name, std::string* host, long* pid) {
  size_t m = name.rfind(kTempMarker);
  if (m == std::string::npos) return false;
  std::stringstream rest(name.substr(m + std::strlen(kTempMarker)));
  std::string pid_text;
  if (!std::getline(rest, *host, '.') || !std::getline(rest, pid_text, '.')) return false;
  char* end = nullptr;
  *pid = std::strtol(pid_text.c_str(), &end, 10);
  return end && *end == '\0' && !pid_text.empty();
}

double AgeSeconds(const fs::path& p) {
  struct stat st;
  if (stat(p.c_str(), &st) != 0) return 0.0;
  return std::difftime(std::time(nullptr), st.st_mtime);
}

}  // namespace

std::string WhyNotUpToDate(const std::string& result_dir, const std::string& input_checksum,
                           const nlohmann::json& options) {
  std::ifstream in(result_dir + "/report.json");
  if (!in) return "no result yet";
  nlohmann::json report;
  try {
    in >> report;
  } catch (const nlohmann::json::exception&) {
    return "report.json is unreadable";
  }
  if (!report.is_object()) return "report.json is unreadable";
  auto version = report.find("scan2bim_version");
  if (version == report.end() || *version != SCAN2BIM_VERSION)
    return "made by another scan2bim version";
  auto input = report.find("input");
  if (input == report.end() || !input->is_object() ||
      input->value("checksum", "") != input_checksum)
    return "the input changed";
  if (report.value("options", nlohmann::json()) != options) return "the options changed";
  const std::string formats =
      options.value("output", nlohmann::json::object()).value("formats", "");
  std::stringstream list(formats);
  for (std::string f; std::getline(list, f, ',');)
    if (f == "ply" && !fs::exists(result_dir + "/labels.ply")) return "labels.ply is missing";
  return "";
}

std::string TempDirFor(const std::string& result_dir) {
  static std::atomic<int> counter{0};
  fs::path final_dir(result_dir);
  std::string name = "." + final_dir.filename().string() + kTempMarker + HostName() + "." +
                     std::to_string(getpid()) + "." + std::to_string(counter++);
  return (final_dir.parent_path() / name).string();
}

bool IsTempName(const std::string& file_name) {
  std::string host;
  long pid = 0;
  return !file_name.empty() && file_name[0] == '.' && ParseTempName(file_name, &host, &pid);
}

size_t RemoveStaleTemporaries(const std::string& out_root) {
  const std::string me = HostName();
  size_t removed = 0;
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::recursive_directory_iterator it(out_root, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::string host;
    long pid = 0;
    if (!IsTempName(name) || !ParseTempName(name, &host, &pid)) continue;
    it.disable_recursion_pending();
    bool dead = host == me ? !ProcessAlive(pid) : AgeSeconds(it->path()) > kForeignTempMaxAgeS;
    if (dead) stale.push_back(it->path());
  }
  // The atomic writes of a killed run leave batch-summary.json.tmp.<pid>.<n>.
  for (fs::directory_iterator it(out_root, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::string prefix = "batch-summary.json.tmp.";
    if (name.compare(0, prefix.size(), prefix) == 0 &&
        !ProcessAlive(std::strtol(name.c_str() + prefix.size(), nullptr, 10)))
      stale.push_back(it->path());
  }
  for (const auto& p : stale) {
    RemoveTree(p.string());
    ++removed;
  }
  return removed;
}

void PublishResult(const std::string& tmp_dir, const std::string& result_dir) {
  if (renameat2(AT_FDCWD, tmp_dir.c_str(), AT_FDCWD, result_dir.c_str(), RENAME_NOREPLACE) == 0)
    return;
  int err = errno;
  if (err == EEXIST || err == ENOTEMPTY) {
    // Swap old and new in one step, then drop the old one (now at tmp_dir).
    if (renameat2(AT_FDCWD, tmp_dir.c_str(), AT_FDCWD, result_dir.c_str(), RENAME_EXCHANGE) == 0) {
      RemoveTree(tmp_dir);
      return;
    }
    err = errno;
  }
  if (err == EINVAL || err == ENOSYS) {
    // No renameat2 on this file system: move the old result aside first; a
    // crash in between leaves no result, so the next run converts again.
    const std::string old = tmp_dir + ".old";
    std::error_code ec;
    if (fs::exists(result_dir, ec) && std::rename(result_dir.c_str(), old.c_str()) != 0)
      throw Error("batch", result_dir, std::string("cannot replace: ") + std::strerror(errno));
    if (std::rename(tmp_dir.c_str(), result_dir.c_str()) == 0) {
      RemoveTree(old);
      return;
    }
    err = errno;
  }
  throw Error("batch", result_dir,
              std::string("cannot move the result into place: ") + std::strerror(err));
}

void RemoveTree(const std::string& path) {
  std::error_code ec;
  fs::remove_all(path, ec);
}

}  // namespace scan2bim::batch
