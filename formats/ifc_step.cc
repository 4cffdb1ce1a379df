#include "internal/ifc_step.h"

#include <cmath>
#include <cstdio>

#include "scan2bim/version.h"

namespace scan2bim::formats::internal::ifc {
namespace {

__extension__ typedef unsigned __int128 U128;

// Decodes one UTF-8 sequence at s[*i], advancing *i; U+FFFD when invalid.
uint32_t NextCodePoint(const std::string& s, size_t* i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  unsigned char c = b(*i);
  int extra = c >= 0xF0 && c < 0xF8 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : -1;
  if (c < 0x80) extra = 0;
  if (extra < 0 || *i + extra >= s.size()) {
    ++*i;
    return 0xFFFD;
  }
  uint32_t cp = extra == 0 ? c : c & (0x3F >> extra);
  for (int k = 1; k <= extra; ++k) {
    if ((b(*i + k) & 0xC0) != 0x80) {
      ++*i;
      return 0xFFFD;
    }
    cp = (cp << 6) | (b(*i + k) & 0x3F);
  }
  *i += extra + 1;
  return cp;
}

bool PlainAscii(uint32_t cp) { return cp >= 0x20 && cp <= 0x7E; }

}  // namespace

std::string Str(const std::string& utf8) {
  std::string out = "'";
  size_t i = 0;
  while (i < utf8.size()) {
    uint32_t cp = NextCodePoint(utf8, &i);
    if (PlainAscii(cp)) {
      if (cp == '\'')
        out += "''";
      else if (cp == '\\')
        out += "\\\\";
      else
        out += static_cast<char>(cp);
      continue;
    }
    // A run of non-ASCII characters shares one \X2\ (or \X4\) ... \X0\ group.
    const bool wide = cp > 0xFFFF;
    out += wide ? "\\X4\\" : "\\X2\\";
    for (;;) {
      char buf[16];
      std::snprintf(buf, sizeof buf, wide ? "%08X" : "%04X", static_cast<unsigned>(cp));
      out += buf;
      if (i >= utf8.size()) break;
      size_t next = i;
      uint32_t n = NextCodePoint(utf8, &next);
      if (PlainAscii(n) || (n > 0xFFFF) != wide) break;
      cp = n;
      i = next;
    }
    out += "\\X0\\";
  }
  return out + "'";
}

std::string Real(double v) {
  if (!std::isfinite(v)) return "0.";
  if (std::abs(v) < 5e-10) return "0.";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10G", v);
  std::string s = buf;
  size_t e = s.find('E');
  std::string mant = s.substr(0, e), exp = e == std::string::npos ? "" : s.substr(e);
  if (mant.find('.') == std::string::npos) mant += '.';
  return mant + exp;
}

std::string Enum(const std::string& name) { return "." + name + "."; }

std::string Ref(int id) { return "#" + std::to_string(id); }

std::string List(const std::vector<std::string>& items) {
  std::string s = "(";
  for (size_t i = 0; i < items.size(); ++i) s += (i ? "," : "") + items[i];
  return s + ")";
}

std::string RefList(const std::vector<int>& ids) {
  std::vector<std::string> items;
  for (int id : ids) items.push_back(Ref(id));
  return List(items);
}

std::string RealList(const std::vector<double>& values) {
  std::vector<std::string> items;
  for (double v : values) items.push_back(Real(v));
  return List(items);
}

std::string EncodeGlobalId(uint64_t high, uint64_t low) {
  static const char kDigits[] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";
  U128 v = (static_cast<U128>(high) << 64) | low;
  // 22 digits of 6 bits hold 132 bits: the first carries the top 2 bits only.
  std::string out(22, '0');
  for (int i = 21; i >= 0; --i) {
    out[i] = kDigits[static_cast<unsigned>(v & 63)];
    v >>= 6;
  }
  return out;
}

void Hash128(const std::string& key, uint64_t* high, uint64_t* low) {
  // FNV-1a, 128-bit: offset basis and prime from the FNV specification.
  U128 h = (static_cast<U128>(0x6c62272e07bb0142ULL) << 64) | 0x62b821756295c58dULL;
  const U128 prime = (static_cast<U128>(0x0000000001000000ULL) << 64) | 0x000000000000013BULL;
  for (unsigned char c : key) {
    h ^= c;
    h *= prime;
  }
  *high = static_cast<uint64_t>(h >> 64);
  *low = static_cast<uint64_t>(h);
}

std::string GlobalId(const std::string& seed, const std::string& key) {
  uint64_t hi, lo;
  Hash128(seed + "\n" + key, &hi, &lo);
  return EncodeGlobalId(hi, lo);
}

int StepFile::Add(const std::string& type, const std::string& args) {
  lines_.push_back(type + "(" + args + ");");
  return static_cast<int>(lines_.size());
}

void StepFile::Write(std::ostream& os, const std::string& file_name,
                     const std::string& description) const {
  os << "ISO-10303-21;\nHEADER;\n";
  os << "FILE_DESCRIPTION((" << Str("ViewDefinition [DesignTransferView]") << ","
     << Str(description) << "),'2;1');\n";
  // A fixed time stamp: the same input gives the same file, byte for byte.
  os << "FILE_NAME(" << Str(file_name) << ",'1970-01-01T00:00:00',(''),(''),"
     << Str(std::string("scan2bim ") + SCAN2BIM_VERSION) << ","
     << Str(std::string("scan2bim ") + SCAN2BIM_VERSION) << ",'');\n";
  os << "FILE_SCHEMA(('IFC4'));\nENDSEC;\nDATA;\n";
  for (size_t i = 0; i < lines_.size(); ++i) os << '#' << (i + 1) << '=' << lines_[i] << '\n';
  os << "ENDSEC;\nEND-ISO-10303-21;\n";
}

}  // namespace scan2bim::formats::internal::ifc
