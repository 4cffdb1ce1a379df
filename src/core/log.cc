#include "scan2bim/core/log.h"

#include <unistd.h>

#include <cstdio>

namespace scan2bim {
namespace {
LogLevel g_level = LogLevel::kInfo;
}

void SetLogLevel(LogLevel level) { g_level = level; }
LogLevel GetLogLevel() { return g_level; }

void LogInfo(const std::string& message) {
  if (g_level >= LogLevel::kInfo) std::fprintf(stderr, "scan2bim: %s\n", message.c_str());
}
void LogVerbose(const std::string& message) {
  if (g_level >= LogLevel::kVerbose) std::fprintf(stderr, "scan2bim: %s\n", message.c_str());
}
void LogWarning(const std::string& message) {
  if (g_level >= LogLevel::kInfo) std::fprintf(stderr, "scan2bim: warning: %s\n", message.c_str());
}

Progress::Progress(std::string step, size_t total)
    : step_(std::move(step)),
      total_(total),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_),
      tty_(isatty(fileno(stderr))) {}

Progress::~Progress() { Done(); }

void Progress::Update(size_t done) {
  if (g_level < LogLevel::kInfo || done_) return;
  auto now = std::chrono::steady_clock::now();
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double since = std::chrono::duration<double>(now - last_print_).count();
  // Only steps over a second are shown; a log file gets a line every 5 s.
  if (elapsed < 1.0 || since < (tty_ ? 0.2 : 5.0)) return;
  last_print_ = now;
  double pct = total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 0.0;
  if (tty_) {
    std::fprintf(stderr, "\rscan2bim: %s %5.1f%% (%.0f s)\x1b[K", step_.c_str(), pct, elapsed);
  } else {
    std::fprintf(stderr, "scan2bim: %s %.1f%% (%.0f s)\n", step_.c_str(), pct, elapsed);
  }
  printed_ = true;
}

void Progress::Done() {
  if (done_) return;
  done_ = true;
  if (!printed_ || g_level < LogLevel::kInfo) return;
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%sscan2bim: %s done (%.1f s)\n", tty_ ? "\r\x1b[K" : "", step_.c_str(),
               elapsed);
}

}  // namespace scan2bim
