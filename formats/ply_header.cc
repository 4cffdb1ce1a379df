#include "internal/ply_header.h"

#include <charconv>

#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

}  // namespace

bool PlyElement::HasLists() const {
  for (const auto& p : props) {
    if (p.is_list) return true;
  }
  return false;
}

size_t PlyElement::ScalarBytes() const {
  size_t n = 0;
  for (const auto& p : props) {
    if (!p.is_list) n += ScalarSize(p.type);
  }
  return n;
}

bool ParsePlyType(std::string_view name, ScalarType* out) {
  struct Entry {
    const char* name;
    ScalarType type;
  };
  static const Entry kTypes[] = {
      {"char", ScalarType::kInt8},      {"int8", ScalarType::kInt8},
      {"uchar", ScalarType::kUInt8},    {"uint8", ScalarType::kUInt8},
      {"short", ScalarType::kInt16},    {"int16", ScalarType::kInt16},
      {"ushort", ScalarType::kUInt16},  {"uint16", ScalarType::kUInt16},
      {"int", ScalarType::kInt32},      {"int32", ScalarType::kInt32},
      {"uint", ScalarType::kUInt32},    {"uint32", ScalarType::kUInt32},
      {"float", ScalarType::kFloat32},  {"float32", ScalarType::kFloat32},
      {"double", ScalarType::kFloat64}, {"float64", ScalarType::kFloat64},
  };
  for (const auto& e : kTypes) {
    if (name == e.name) {
      *out = e.type;
      return true;
    }
  }
  return false;
}

namespace {

// A header line's parts; `bad` makes the error naming the line.
using Words = std::vector<std::string_view>;

template <class Bad>
PlyEncoding EncodingOf(std::string_view name, const Bad& bad) {
  if (name == "ascii") return PlyEncoding::kAscii;
  if (name == "binary_little_endian") return PlyEncoding::kBinaryLittleEndian;
  if (name == "binary_big_endian") return PlyEncoding::kBinaryBigEndian;
  throw bad("unknown encoding '" + std::string(name) + "'");
}

template <class Bad>
PlyElement ElementOf(const Words& w, const Bad& bad) {
  if (w.size() != 3) throw bad("expected 'element <name> <count>'");
  PlyElement e;
  e.name = std::string(w[1]);
  auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
  if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size()) {
    throw bad("invalid element count '" + std::string(w[2]) + "'");
  }
  return e;
}

template <class Bad>
PlyProperty PropertyOf(const Words& w, const Bad& bad) {
  PlyProperty p;
  if (w.size() == 5 && w[1] == "list") {
    p.is_list = true;
    if (!ParsePlyType(w[2], &p.count_type) || !IsIntegerType(p.count_type)) {
      throw bad("invalid list count type '" + std::string(w[2]) + "'");
    }
    if (!ParsePlyType(w[3], &p.type)) {
      throw bad("unknown property type '" + std::string(w[3]) + "'");
    }
    p.name = std::string(w[4]);
  } else if (w.size() == 3) {
    if (!ParsePlyType(w[1], &p.type)) {
      throw bad("unknown property type '" + std::string(w[1]) + "'");
    }
    p.name = std::string(w[2]);
  } else {
    throw bad("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
  }
  return p;
}

}  // namespace

PlyHeader ParsePlyHeader(const MappedFile& file) {
  const std::string& path = file.path();
  std::string_view text = file.view();
  PlyHeader h;
  size_t pos = 0;
  size_t line_no = 0;
  bool have_format = false;
  bool ended = false;
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) break;
    std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    auto bad = [&](const std::string& why) {
      return Error("read", path, "PLY header line " + std::to_string(line_no) + ": " + why);
    };
    if (line_no == 1) {
      if (line != "ply") throw Error("read", path, "not a PLY file (first line is not 'ply')");
      continue;
    }
    auto w = SplitWords(line);
    if (w.empty()) continue;
    if (w[0] == "comment" || w[0] == "obj_info") {
      size_t start = line.find(w[0]) + w[0].size();
      while (start < line.size() && (line[start] == ' ' || line[start] == '\t')) ++start;
      h.comments.emplace_back(line.substr(start));
    } else if (w[0] == "format") {
      if (w.size() < 2) throw bad("format line without an encoding");
      h.encoding = EncodingOf(w[1], bad);
      have_format = true;
    } else if (w[0] == "element") {
      h.elements.push_back(ElementOf(w, bad));
    } else if (w[0] == "property") {
      if (h.elements.empty()) throw bad("property before any element");
      h.elements.back().props.push_back(PropertyOf(w, bad));
    } else if (w[0] == "end_header") {
      ended = true;
      break;
    } else {
      throw bad("unknown keyword '" + std::string(w[0]) + "'");
    }
  }
  if (!ended) throw Error("read", path, "PLY header has no end_header line (truncated file?)");
  if (!have_format) throw Error("read", path, "PLY header has no format line");
  h.data_offset = pos;
  return h;
}

}  // namespace scan2bim::formats::internal
