// ISO 10303-21 (STEP physical file) encoding for the IFC writer: strings,
// reals, IFC GlobalIds and a numbered entity list.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace scan2bim::formats::internal::ifc {

// A STEP string literal with quotes: ' -> '', \ -> \\, every character
// outside printable ASCII as \X2\HHHH\X0\ (or \X4\HHHHHHHH\X0\ beyond the
// BMP). Input is UTF-8; an invalid byte is encoded as U+FFFD.
std::string Str(const std::string& utf8);

// A STEP real: always with a decimal point ("1.", "0.25", "1.E-05"); values
// within 5e-10 of zero are written "0.".
std::string Real(double v);

// An enumeration value: ".NAME.".
std::string Enum(const std::string& name);

// "#id".
std::string Ref(int id);

// "(a,b,c)" from already encoded items.
std::string List(const std::vector<std::string>& items);
std::string RefList(const std::vector<int>& ids);
std::string RealList(const std::vector<double>& values);

// The 22-character IFC GlobalId (IFC base64: 0-9A-Za-z_$) of a 128-bit
// value given as its high and low 64 bits.
std::string EncodeGlobalId(uint64_t high, uint64_t low);

// 128-bit FNV-1a of `key` as (high, low).
void Hash128(const std::string& key, uint64_t* high, uint64_t* low);

// The deterministic GlobalId of `key` under `seed` (the input checksum).
std::string GlobalId(const std::string& seed, const std::string& key);

// The DATA section under construction: entities numbered from 1 in order.
class StepFile {
 public:
  // Adds "#n=TYPE(args);" and returns n.
  int Add(const std::string& type, const std::string& args);
  size_t size() const { return lines_.size(); }
  // Writes the whole file: header (schema IFC4) and DATA section.
  void Write(std::ostream& os, const std::string& file_name, const std::string& description) const;

 private:
  std::vector<std::string> lines_;
};

}  // namespace scan2bim::formats::internal::ifc
