// Text point clouds: XYZ, PTS, TXT, CSV, ASC. Whitespace, comma or semicolon
// separated; an optional PTS point-count line; an optional header of column
// names (possibly behind '#' or '//'); otherwise columns by count.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>

#include "internal/chunk_reader.h"
#include "internal/columns.h"
#include "internal/readers.h"
#include "internal/text_scan.h"
#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

enum class Role { kX, kY, kZ, kNx, kNy, kNz, kR, kG, kB, kIntensity, kExtra, kSkip };

struct Line {
  const char* begin;
  const char* end;  // the '\n' or the end of the file
};

std::vector<std::string> Tokens(const char* p, const char* e) {
  std::vector<std::string> out;
  while ((p = SkipSeparators(p, e)) < e) {
    const char* t = TokenEnd(p, e);
    std::string s(p, t);
    // Quoted CSV headers: "X","Y".
    s.erase(std::remove(s.begin(), s.end(), '"'), s.end());
    out.push_back(s);
    p = t;
  }
  return out;
}

bool AllNumeric(const char* p, const char* e, size_t* count) {
  *count = 0;
  while ((p = SkipSeparators(p, e)) < e) {
    double v;
    const char* q = ParseNumber(p, e, &v);
    if (!q) return false;
    p = q;
    ++*count;
  }
  return true;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Role RoleOfName(const std::string& name) {
  const std::string n = Lower(name);
  struct Entry {
    const char* name;
    Role role;
  };
  static const Entry kNames[] = {
      {"x", Role::kX},
      {"y", Role::kY},
      {"z", Role::kZ},
      {"nx", Role::kNx},
      {"ny", Role::kNy},
      {"nz", Role::kNz},
      {"normal_x", Role::kNx},
      {"normal_y", Role::kNy},
      {"normal_z", Role::kNz},
      {"r", Role::kR},
      {"g", Role::kG},
      {"b", Role::kB},
      {"red", Role::kR},
      {"green", Role::kG},
      {"blue", Role::kB},
      {"i", Role::kIntensity},
      {"intensity", Role::kIntensity},
      {"scalar_intensity", Role::kIntensity},
  };
  for (const auto& e : kNames) {
    if (n == e.name) return e.role;
  }
  return Role::kExtra;
}

// Column roles of header-less files, by the usual conventions.
std::vector<Role> RolesByCount(size_t n, std::vector<std::string>* warnings) {
  using R = Role;
  switch (n) {
    case 3:
      return {R::kX, R::kY, R::kZ};
    case 4:
      return {R::kX, R::kY, R::kZ, R::kIntensity};
    case 6:
      return {R::kX, R::kY, R::kZ, R::kR, R::kG, R::kB};
    case 7:
      return {R::kX, R::kY, R::kZ, R::kIntensity, R::kR, R::kG, R::kB};
  }
  warnings->push_back(std::to_string(n) +
                      " columns and no header: only the first three (x y z) are used");
  std::vector<Role> roles(n, R::kSkip);
  roles[0] = R::kX, roles[1] = R::kY, roles[2] = R::kZ;
  return roles;
}

uint8_t ToColor(double v) {
  if (!(v > 0)) return 0;
  return v >= 255 ? 255 : static_cast<uint8_t>(v + 0.5);
}

class TextChunks : public ChunkReader {
 public:
  TextChunks(const MappedFile& f, const std::string& format);
  bool Next(size_t max_records, PointCloud* chunk) override;
  uint64_t CountRecords() override;

 private:
  Line NextLine(const char* from) const {
    const void* nl = std::memchr(from, '\n', static_cast<size_t>(end_ - from));
    return Line{from, nl ? static_cast<const char*>(nl) : end_};
  }
  std::string LineNo(const char* at) const { return std::to_string(LineNumberAt(begin_, at)); }
  const char* Preamble();
  void SetRoles(const char* data);
  bool ParseLine(const Line& l, PointCloud* chunk);
  void IntColumns(PointCloud* chunk);

  const MappedFile& f_;
  const char* begin_;
  const char* end_;
  const char* p_ = nullptr;     // the next line
  const char* data_ = nullptr;  // the first data line
  std::vector<std::string> names_;
  bool have_header_ = false, have_count_ = false;
  size_t ncols_ = 0;
  int col_[12];
  std::vector<size_t> extras_;
  bool normals_ = false, colors_ = false, intensity_ = false;
  std::vector<double> v_;
  std::vector<std::vector<double>> extra_values_;
  std::vector<bool> extra_int_;  // which extra columns are int fields (first chunk)
  size_t truncated_ = 0;         // later chunks: non-integer values cut to integers
  bool have_offset_ = false;
  bool first_ = true;
  uint64_t found_ = 0;  // data lines so far
};

// The preamble: blank lines, comments, a PTS count, a header, then data.
// Returns the first data line.
const char* TextChunks::Preamble() {
  const char* p = begin_;
  if (f_.size() >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;  // UTF-8 BOM
  while (p < end_) {
    Line l = NextLine(p);
    const char* q = SkipSeparators(l.begin, l.end);
    p = l.end < end_ ? l.end + 1 : end_;
    if (q == l.end) continue;
    const bool commented = *q == '#' || (l.end - q >= 2 && q[0] == '/' && q[1] == '/');
    if (commented) {
      q += *q == '#' ? 1 : 2;
      auto t = Tokens(q, l.end);
      bool names_xyz = t.size() >= 3 && Lower(t[0]) == "x" && Lower(t[1]) == "y";
      if (!have_header_ && names_xyz) names_ = t, have_header_ = true;
      continue;
    }
    size_t n = 0;
    if (AllNumeric(q, l.end, &n)) {
      const char* t = TokenEnd(q, l.end);
      if (n == 1 && !have_count_ && !have_header_ && IsUnsignedInteger(q, t)) {
        std::from_chars(q, t, declared_);
        have_count_ = true;
        continue;
      }
      ncols_ = n;
      return l.begin;
    } else if (!have_header_) {
      names_ = Tokens(q, l.end);
      have_header_ = true;
    } else {
      throw Error("read", f_.path(), "line " + LineNo(q) + ": non-numeric values in a data line");
    }
  }
  throw Error("read", f_.path(), "no lines of numbers found (not a text point cloud?)");
}

void TextChunks::SetRoles(const char* data) {
  const std::string& path = f_.path();
  if (ncols_ < 3) {
    throw Error("read", path,
                "line " + LineNo(data) + ": expected at least 3 values (x y z), found " +
                    std::to_string(ncols_));
  }
  std::vector<Role> roles;
  if (have_header_) {
    if (names_.size() != ncols_) {
      throw Error("read", path,
                  "the header names " + std::to_string(names_.size()) + " columns but line " +
                      LineNo(data) + " has " + std::to_string(ncols_) + " values");
    }
    for (const auto& n : names_) roles.push_back(RoleOfName(n));
    meta_.fields = names_;
  } else {
    roles = RolesByCount(ncols_, &meta_.warnings);
    static const char* kRoleNames[] = {"x", "y", "z", "nx",        "ny", "nz",
                                       "r", "g", "b", "intensity", "",   ""};
    for (size_t i = 0; i < ncols_; ++i) {
      std::string n = kRoleNames[static_cast<int>(roles[i])];
      meta_.fields.push_back(n.empty() ? "column" + std::to_string(i + 1) : n);
    }
  }
  std::fill(col_, col_ + 12, -1);
  for (size_t i = 0; i < ncols_; ++i) {
    if (roles[i] == Role::kExtra) extras_.push_back(i);
    int& c = col_[static_cast<int>(roles[i])];
    if (roles[i] != Role::kExtra && roles[i] != Role::kSkip && c < 0) c = static_cast<int>(i);
  }
  auto has = [&](Role r) { return col_[static_cast<int>(r)] >= 0; };
  if (!has(Role::kX) || !has(Role::kY) || !has(Role::kZ)) {
    throw Error("read", path, "the header has no x, y and z columns");
  }
  normals_ = has(Role::kNx) && has(Role::kNy) && has(Role::kNz);
  colors_ = has(Role::kR) && has(Role::kG) && has(Role::kB);
  intensity_ = has(Role::kIntensity);
  v_.resize(ncols_);
  extra_values_.resize(extras_.size());
}

TextChunks::TextChunks(const MappedFile& f, const std::string& format)
    : f_(f), begin_(f.chars()), end_(f.chars() + f.size()) {
  meta_.format = format;
  p_ = data_ = Preamble();
  SetRoles(p_);
  // A guess of the point count from the first lines' lengths.
  const char* q = p_;
  size_t lines = 0;
  for (; q < end_ && lines < 1000; ++lines) {
    const char* e = NextLine(q).end;
    q = e < end_ ? e + 1 : end_;
  }
  const double per_line = static_cast<double>(q - p_) / std::max<size_t>(1, lines);
  estimated_ = static_cast<uint64_t>(static_cast<double>(end_ - p_) / std::max(1.0, per_line));
}

// Parses one line into the chunk; false for blank and comment lines.
bool TextChunks::ParseLine(const Line& l, PointCloud* chunk) {
  const std::string& path = f_.path();
  const char* q = SkipSeparators(l.begin, l.end);
  if (q == l.end || *q == '#' || (l.end - q >= 2 && q[0] == '/' && q[1] == '/')) return false;
  size_t j = 0;
  for (; (q = SkipSeparators(q, l.end)) < l.end; ++j) {
    if (j == ncols_) {
      throw Error("read", path,
                  "line " + LineNo(q) + ": more than the " + std::to_string(ncols_) +
                      " values of the first data line");
    }
    const char* e = ParseNumber(q, l.end, &v_[j]);
    if (!e)
      throw Error("read", path,
                  "line " + LineNo(q) + ": non-numeric value " + QuoteToken(q, l.end));
    q = e;
  }
  if (j != ncols_) {
    throw Error("read", path,
                "line " + LineNo(l.begin) + ": expected " + std::to_string(ncols_) +
                    " values, found " + std::to_string(j));
  }
  auto at = [&](Role r) { return v_[col_[static_cast<int>(r)]]; };
  const Eigen::Vector3d xyz(at(Role::kX), at(Role::kY), at(Role::kZ));
  if (!xyz.allFinite()) {
    ++chunk->dropped_nonfinite;
    return true;
  }
  // One pass: the first point decides the offset that keeps floats precise
  // for georeferenced coordinates (UTM eastings and northings).
  if (!have_offset_) meta_.offset = ChooseOffset(xyz, xyz), have_offset_ = true;
  const Eigen::Vector3f pt = (xyz - meta_.offset).cast<float>();
  if (!pt.allFinite()) {
    ++chunk->dropped_nonfinite;
    return true;
  }
  chunk->points.push_back(pt);
  if (normals_) {
    Eigen::Vector3f n(ToFloat(at(Role::kNx)), ToFloat(at(Role::kNy)), ToFloat(at(Role::kNz)));
    chunk->normals.push_back(n.allFinite() ? n : Eigen::Vector3f::Zero());
  }
  if (colors_) {
    chunk->colors.push_back({ToColor(at(Role::kR)), ToColor(at(Role::kG)), ToColor(at(Role::kB))});
  }
  if (intensity_) chunk->intensity.push_back(ToFloat(at(Role::kIntensity)));
  for (size_t k = 0; k < extras_.size(); ++k) extra_values_[k].push_back(v_[extras_[k]]);
  return true;
}

// Named extra columns holding only integers (in the first chunk) become int fields.
void TextChunks::IntColumns(PointCloud* chunk) {
  auto integral = [](double d) {
    return d == std::floor(d) && d >= -2147483648.0 && d <= 2147483647.0;
  };
  for (size_t k = 0; k < extras_.size(); ++k) {
    auto& vals = extra_values_[k];
    if (first_) {
      extra_int_.push_back(std::all_of(vals.begin(), vals.end(), integral));
      if (!extra_int_[k])
        chunk->warnings.push_back("column '" + names_[extras_[k]] + "' is not integer; ignored");
    }
    if (extra_int_[k]) {
      auto& out = chunk->int_fields[names_[extras_[k]]];
      out.assign(vals.size(), 0);
      for (size_t i = 0; i < vals.size(); ++i) {
        const double d = std::clamp(vals[i], -2147483648.0, 2147483647.0);
        truncated_ += !integral(vals[i]);
        out[i] = d == d ? static_cast<int32_t>(d) : 0;
      }
    }
    vals.clear();
  }
}

uint64_t TextChunks::CountRecords() {
  if (have_count_) return declared_;
  constexpr size_t kWindow = size_t{64} << 20;  // dropped behind the count (streams)
  uint64_t n = 0;
  for (const char* w = data_; w < end_;) {
    const char* e = std::min(end_, w + kWindow);
    for (const char* q = w; (q = static_cast<const char*>(std::memchr(q, '\n', e - q))); ++q) ++n;
    w = e;
    f_.Release(static_cast<size_t>(w - begin_));
  }
  if (end_ > data_ && end_[-1] != '\n') ++n;
  f_.Restart();
  return n;
}

bool TextChunks::Next(size_t max_records, PointCloud* chunk) {
  ResetChunk(chunk);
  if (p_ >= end_ && !first_) return false;
  // Reserve from the first line's length; bounded by the file size.
  const size_t first_len = static_cast<size_t>(NextLine(p_).end - p_) + 1;
  const size_t left = static_cast<size_t>(end_ - p_);
  const size_t guess = std::min(left / first_len * 11 / 10 + 16, left / 6 + 1);
  chunk->points.reserve(std::min(guess, max_records));
  size_t n = 0;
  while (p_ < end_ && n < max_records) {
    Line l = NextLine(p_);
    p_ = l.end < end_ ? l.end + 1 : end_;
    n += ParseLine(l, chunk);
  }
  found_ += n;
  IntColumns(chunk);
  first_ = false;
  if (p_ >= end_) {
    if (truncated_ > 0) {
      chunk->warnings.push_back(std::to_string(truncated_) +
                                " non-integer values in integer columns (integer in the first "
                                "chunk) cut to integers");
    }
    if (have_count_ && declared_ != found_) {
      chunk->warnings.push_back("the point-count line says " + std::to_string(declared_) +
                                " points, the file has " + std::to_string(found_));
    }
  }
  f_.Release(static_cast<size_t>(p_ - begin_));
  AfterChunk(chunk);
  return n > 0;
}

}  // namespace

PointCloud ReadText(const MappedFile& f, const std::string& format) {
  TextChunks reader(f, format);
  return ReadWhole(reader, f.path());
}

std::unique_ptr<ChunkReader> OpenTextChunks(const MappedFile& f, const std::string& format) {
  return std::make_unique<TextChunks>(f, format);
}

}  // namespace scan2bim::formats::internal
