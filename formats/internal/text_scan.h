// Helpers for the text parsers: separators, number tokens and error context.
// Numbers go through std::from_chars over the mapped buffer (no iostreams).
#pragma once

#include <cstddef>
#include <string>

namespace scan2bim::formats::internal {

// Field separators inside a line (the text formats accept all of them).
inline bool IsSeparator(char c) {
  return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r';
}
inline bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

inline const char* SkipSeparators(const char* p, const char* end) {
  while (p < end && IsSeparator(*p)) ++p;
  return p;
}
inline const char* SkipSpace(const char* p, const char* end) {
  while (p < end && IsSpace(*p)) ++p;
  return p;
}
// End of the token starting at p (first separator or newline).
inline const char* TokenEnd(const char* p, const char* end) {
  while (p < end && !IsSeparator(*p) && *p != '\n') ++p;
  return p;
}
// Start of the next line after p.
inline const char* NextLine(const char* p, const char* end) {
  while (p < end && *p != '\n') ++p;
  return p < end ? p + 1 : end;
}

// Parses the number token at p (decimal, exponent, "nan", "inf", leading
// sign). Returns the end of the token, or nullptr when the token is not
// exactly one number.
const char* ParseNumber(const char* p, const char* end, double* out);

// True when the token [p, e) is a plain unsigned decimal integer.
bool IsUnsignedInteger(const char* p, const char* e);

// 1-based line number of position p.
size_t LineNumberAt(const char* begin, const char* p);

// The token at p, quoted and shortened for error messages.
std::string QuoteToken(const char* p, const char* end);

}  // namespace scan2bim::formats::internal
