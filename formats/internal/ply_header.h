// The PLY header: encoding, elements with their properties, comments.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "columns.h"
#include "mapped_file.h"

namespace scan2bim::formats::internal {

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::kFloat32;  // the item type for lists
  bool is_list = false;
  ScalarType count_type = ScalarType::kUInt8;  // lists only
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> props;

  bool HasLists() const;
  size_t ScalarBytes() const;  // bytes of the non-list properties of one instance
};

enum class PlyEncoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::kAscii;
  std::vector<PlyElement> elements;
  std::vector<std::string> comments;  // text after "comment " (and obj_info lines)
  size_t data_offset = 0;             // first byte after the end_header line
};

// Parses "char".."double" and "int8".."float64"; false when unknown.
bool ParsePlyType(std::string_view name, ScalarType* out);

// Throws Error("read", file.path(), ...) on a malformed header.
PlyHeader ParsePlyHeader(const MappedFile& file);

}  // namespace scan2bim::formats::internal
