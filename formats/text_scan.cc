#include "internal/text_scan.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cstring>

namespace scan2bim::formats::internal {

const char* ParseNumber(const char* p, const char* end, double* out) {
  const char* start = p;
  if (p < end && *p == '+') ++p;  // from_chars rejects a leading '+'
  auto r = std::from_chars(p, end, *out);
  if (r.ec == std::errc::result_out_of_range) {
    // Overflow/underflow: strtod gives the IEEE answer (inf or 0).
    const char* e = TokenEnd(start, end);
    std::string tok(start, e);
    char* stop = nullptr;
    *out = std::strtod(tok.c_str(), &stop);
    return stop == tok.c_str() + tok.size() ? e : nullptr;
  }
  if (r.ec != std::errc()) return nullptr;
  if (r.ptr < end && !IsSeparator(*r.ptr) && *r.ptr != '\n') return nullptr;
  return r.ptr;
}

bool IsUnsignedInteger(const char* p, const char* e) {
  if (p == e) return false;
  for (; p < e; ++p) {
    if (*p < '0' || *p > '9') return false;
  }
  return true;
}

size_t LineNumberAt(const char* begin, const char* p) {
  return 1 + static_cast<size_t>(std::count(begin, p, '\n'));
}

std::string QuoteToken(const char* p, const char* end) {
  const char* e = TokenEnd(p, end);
  size_t n = std::min<size_t>(static_cast<size_t>(e - p), 40);
  std::string s(p, n);
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  }
  return "'" + s + (static_cast<size_t>(e - p) > n ? "...'" : "'");
}

}  // namespace scan2bim::formats::internal
