// Text point clouds: XYZ, PTS, TXT, CSV, ASC. Whitespace, comma or semicolon
// separated; an optional PTS point-count line; an optional header of column
// names (possibly behind '#' or '//'); otherwise columns by count.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>

#include "columns.h"
#include "readers.h"
#include "scan2bim/core/error.h"
#include "text_scan.h"

namespace scan2bim::formats_internal {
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

}  // namespace

PointCloud ReadText(const MappedFile& f, const std::string& format) {
  const std::string& path = f.path();
  const char* begin = f.chars();
  const char* end = begin + f.size();
  const char* p = begin;
  if (f.size() >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;  // UTF-8 BOM
  auto next_line = [&](const char* from) {
    const void* nl = std::memchr(from, '\n', static_cast<size_t>(end - from));
    return Line{from, nl ? static_cast<const char*>(nl) : end};
  };
  auto line_no = [&](const char* at) { return std::to_string(LineNumberAt(begin, at)); };

  PointCloud cloud;
  cloud.format = format;
  std::vector<std::string> names;
  bool have_header = false, have_count = false;
  uint64_t declared = 0;
  size_t ncols = 0;
  const char* data = nullptr;
  // The preamble: blank lines, comments, a PTS count, a header, then data.
  while (p < end && !data) {
    Line l = next_line(p);
    const char* q = SkipSeparators(l.begin, l.end);
    p = l.end < end ? l.end + 1 : end;
    if (q == l.end) continue;
    const bool commented = *q == '#' || (l.end - q >= 2 && q[0] == '/' && q[1] == '/');
    if (commented) {
      q += *q == '#' ? 1 : 2;
      auto t = Tokens(q, l.end);
      bool names_xyz = t.size() >= 3 && Lower(t[0]) == "x" && Lower(t[1]) == "y";
      if (!have_header && names_xyz) names = t, have_header = true;
      continue;
    }
    size_t n = 0;
    if (AllNumeric(q, l.end, &n)) {
      const char* t = TokenEnd(q, l.end);
      if (n == 1 && !have_count && !have_header && IsUnsignedInteger(q, t)) {
        std::from_chars(q, t, declared);
        have_count = true;
        continue;
      }
      data = l.begin;
      ncols = n;
    } else if (!have_header) {
      names = Tokens(q, l.end);
      have_header = true;
    } else {
      throw Error("read", path, "line " + line_no(q) + ": non-numeric values in a data line");
    }
  }
  if (!data) throw Error("read", path, "no lines of numbers found (not a text point cloud?)");
  if (ncols < 3) {
    throw Error("read", path,
                "line " + line_no(data) + ": expected at least 3 values (x y z), found " +
                    std::to_string(ncols));
  }

  std::vector<Role> roles;
  if (have_header) {
    if (names.size() != ncols) {
      throw Error("read", path,
                  "the header names " + std::to_string(names.size()) + " columns but line " +
                      line_no(data) + " has " + std::to_string(ncols) + " values");
    }
    for (const auto& n : names) roles.push_back(RoleOfName(n));
    cloud.fields = names;
  } else {
    roles = RolesByCount(ncols, &cloud.warnings);
    static const char* kRoleNames[] = {"x", "y", "z", "nx",        "ny", "nz",
                                       "r", "g", "b", "intensity", "",   ""};
    for (size_t i = 0; i < ncols; ++i) {
      std::string n = kRoleNames[static_cast<int>(roles[i])];
      cloud.fields.push_back(n.empty() ? "column" + std::to_string(i + 1) : n);
    }
  }
  int col[12];
  std::fill(col, col + 12, -1);
  std::vector<size_t> extras;
  for (size_t i = 0; i < ncols; ++i) {
    if (roles[i] == Role::kExtra) extras.push_back(i);
    int& c = col[static_cast<int>(roles[i])];
    if (roles[i] != Role::kExtra && roles[i] != Role::kSkip && c < 0) c = static_cast<int>(i);
  }
  auto has = [&](Role r) { return col[static_cast<int>(r)] >= 0; };
  if (!has(Role::kX) || !has(Role::kY) || !has(Role::kZ)) {
    throw Error("read", path, "the header has no x, y and z columns");
  }
  const bool normals = has(Role::kNx) && has(Role::kNy) && has(Role::kNz);
  const bool colors = has(Role::kR) && has(Role::kG) && has(Role::kB);
  const bool intensity = has(Role::kIntensity);

  // Reserve from the first line's length; bounded by the file size.
  const size_t first_len = static_cast<size_t>(next_line(data).end - data) + 1;
  const size_t guess = std::min(static_cast<size_t>(end - data) / first_len * 11 / 10 + 16,
                                static_cast<size_t>(end - data) / 6 + 1);
  cloud.points.reserve(guess);
  std::vector<std::vector<double>> extra_values(extras.size());
  std::vector<double> v(ncols);
  auto at = [&](Role r) { return v[col[static_cast<int>(r)]]; };
  bool have_offset = false;
  for (p = data; p < end;) {
    Line l = next_line(p);
    p = l.end < end ? l.end + 1 : end;
    const char* q = SkipSeparators(l.begin, l.end);
    if (q == l.end || *q == '#' || (l.end - q >= 2 && q[0] == '/' && q[1] == '/')) continue;
    size_t j = 0;
    for (; (q = SkipSeparators(q, l.end)) < l.end; ++j) {
      if (j == ncols) {
        throw Error("read", path,
                    "line " + line_no(q) + ": more than the " + std::to_string(ncols) +
                        " values of the first data line");
      }
      const char* e = ParseNumber(q, l.end, &v[j]);
      if (!e) {
        throw Error("read", path,
                    "line " + line_no(q) + ": non-numeric value " + QuoteToken(q, l.end));
      }
      q = e;
    }
    if (j != ncols) {
      throw Error("read", path,
                  "line " + line_no(l.begin) + ": expected " + std::to_string(ncols) +
                      " values, found " + std::to_string(j));
    }
    const Eigen::Vector3d xyz(at(Role::kX), at(Role::kY), at(Role::kZ));
    if (!xyz.allFinite()) {
      ++cloud.dropped_nonfinite;
      continue;
    }
    // One pass: the first point decides the offset that keeps floats precise
    // for georeferenced coordinates (UTM eastings and northings).
    if (!have_offset) cloud.offset = ChooseOffset(xyz, xyz), have_offset = true;
    const Eigen::Vector3f pt = (xyz - cloud.offset).cast<float>();
    if (!pt.allFinite()) {
      ++cloud.dropped_nonfinite;
      continue;
    }
    cloud.points.push_back(pt);
    if (normals) {
      Eigen::Vector3f n(ToFloat(at(Role::kNx)), ToFloat(at(Role::kNy)), ToFloat(at(Role::kNz)));
      cloud.normals.push_back(n.allFinite() ? n : Eigen::Vector3f::Zero());
    }
    if (colors) {
      cloud.colors.push_back({ToColor(at(Role::kR)), ToColor(at(Role::kG)), ToColor(at(Role::kB))});
    }
    if (intensity) cloud.intensity.push_back(ToFloat(at(Role::kIntensity)));
    for (size_t k = 0; k < extras.size(); ++k) extra_values[k].push_back(v[extras[k]]);
  }

  // Named extra columns holding only integers become int fields.
  for (size_t k = 0; k < extras.size(); ++k) {
    const auto& vals = extra_values[k];
    bool integral = std::all_of(vals.begin(), vals.end(), [](double d) {
      return d == std::floor(d) && d >= -2147483648.0 && d <= 2147483647.0;
    });
    if (!integral) {
      cloud.warnings.push_back("column '" + names[extras[k]] + "' is not integer; ignored");
      continue;
    }
    auto& out = cloud.int_fields[names[extras[k]]];
    out.assign(vals.size(), 0);
    for (size_t i = 0; i < vals.size(); ++i) out[i] = static_cast<int32_t>(vals[i]);
  }
  const uint64_t found = cloud.points.size() + cloud.dropped_nonfinite;
  if (have_count && declared != found) {
    cloud.warnings.push_back("the point-count line says " + std::to_string(declared) +
                             " points, the file has " + std::to_string(found));
  }
  FinishCloud(path, &cloud);
  return cloud;
}

}  // namespace scan2bim::formats_internal
