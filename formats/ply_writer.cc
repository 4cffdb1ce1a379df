// Binary little-endian PLY writers: the full cloud (readable back exactly by
// ReadPly) and the labels.ply output contract.
#include <cstdio>
#include <cstring>
#include <ostream>

#include "bytes.h"
#include "columns.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/write_ply.h"

namespace scan2bim {
namespace {

using formats_internal::StoreLE;

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// PLY names cannot hold whitespace.
std::string PlyName(std::string s) {
  for (char& c : s) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  }
  return s.empty() ? "unnamed" : s;
}

void CheckSize(const std::string& path, const char* what, size_t got, size_t n) {
  if (got != 0 && got != n) {
    throw Error("write", path,
                std::string(what) + " has " + std::to_string(got) + " values for " +
                    std::to_string(n) + " points");
  }
}

// Writes n records of `stride` bytes, each filled by fill(i, dst), in chunks.
template <class Fill>
void WriteRecords(std::ostream& out, size_t n, size_t stride, Fill&& fill) {
  const size_t per_chunk = std::max<size_t>(1, (1 << 20) / stride);
  std::vector<uint8_t> buf(std::min(n, per_chunk) * stride);
  for (size_t start = 0; start < n; start += per_chunk) {
    const size_t m = std::min(per_chunk, n - start);
    for (size_t j = 0; j < m; ++j) fill(start + j, buf.data() + j * stride);
    out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(m * stride));
  }
}

// labels.ply names its fields scalar_<name>: CloudCompare loads an int
// property as a scalar field only with that prefix; ReadPly strips it again.
constexpr const char* kLabelPrefix = "scalar_";

}  // namespace

void WritePointCloudPly(const std::string& path, const PointCloud& cloud) {
  const size_t n = cloud.size();
  CheckSize(path, "normals", cloud.normals.size(), n);
  CheckSize(path, "colors", cloud.colors.size(), n);
  CheckSize(path, "intensity", cloud.intensity.size(), n);
  CheckSize(path, "origin_index", cloud.origin_index.size(), n);
  const bool stations = !cloud.origin_index.empty();
  std::vector<std::pair<std::string, const std::vector<int32_t>*>> ints;
  for (const auto& [name, values] : cloud.int_fields) {
    CheckSize(path, ("int field '" + name + "'").c_str(), values.size(), n);
    if (values.size() != n) continue;
    if (stations && name == "station") continue;  // origin_index is written as `station`
    ints.emplace_back(PlyName(name), &values);
  }
  if (stations) ints.emplace_back("station", &cloud.origin_index);

  const bool doubles = !cloud.offset.isZero();
  std::string h = "ply\nformat binary_little_endian 1.0\ncomment scan2bim point cloud\n";
  if (doubles) {
    h += "comment scan2bim offset " + Number(cloud.offset.x()) + " " + Number(cloud.offset.y()) +
         " " + Number(cloud.offset.z()) + "\n";
  }
  for (const auto& o : cloud.sensor_origins) {
    Eigen::Vector3d p = o.cast<double>() + cloud.offset;  // in file coordinates
    h += "comment scan2bim sensor_origin " + Number(p.x()) + " " + Number(p.y()) + " " +
         Number(p.z()) + "\n";
  }
  h += "element vertex " + std::to_string(n) + "\n";
  const char* pos_type = doubles ? "double" : "float";
  for (const char* axis : {"x", "y", "z"})
    h += std::string("property ") + pos_type + " " + axis + "\n";
  if (cloud.has_normals()) h += "property float nx\nproperty float ny\nproperty float nz\n";
  if (cloud.has_colors()) h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!cloud.intensity.empty()) h += "property float intensity\n";
  for (const auto& f : ints) h += "property int " + f.first + "\n";
  h += "end_header\n";

  const size_t stride = (doubles ? 24 : 12) + (cloud.has_normals() ? 12 : 0) +
                        (cloud.has_colors() ? 3 : 0) + (cloud.intensity.empty() ? 0 : 4) +
                        4 * ints.size();
  WriteFileAtomically(path, "write", [&](std::ostream& out) {
    out.write(h.data(), static_cast<std::streamsize>(h.size()));
    WriteRecords(out, n, stride, [&](size_t i, uint8_t* d) {
      const Eigen::Vector3f& p = cloud.points[i];
      for (int a = 0; a < 3; ++a) {
        if (doubles) {
          StoreLE(d, static_cast<double>(p[a]) + cloud.offset[a]);
          d += 8;
        } else {
          StoreLE(d, p[a]);
          d += 4;
        }
      }
      if (cloud.has_normals()) {
        for (int a = 0; a < 3; ++a, d += 4) StoreLE(d, cloud.normals[i][a]);
      }
      if (cloud.has_colors()) {
        std::memcpy(d, cloud.colors[i].data(), 3);
        d += 3;
      }
      if (!cloud.intensity.empty()) {
        StoreLE(d, cloud.intensity[i]);
        d += 4;
      }
      for (const auto& f : ints) {
        StoreLE(d, (*f.second)[i]);
        d += 4;
      }
    });
  });
}

void WriteLabelsPly(
    const std::string& path, const std::vector<Eigen::Vector3d>& points,
    const std::vector<std::pair<std::string, const std::vector<int32_t>*>>& fields) {
  const size_t n = points.size();
  // Georeferenced coordinates (beyond 10 km) need doubles to keep millimetres.
  bool doubles = false;
  for (const Eigen::Vector3d& p : points) doubles = doubles || p.cwiseAbs().maxCoeff() > 1e4;
  const std::string pos_type = doubles ? "double" : "float";
  std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) + "\n";
  for (const char* axis : {"x", "y", "z"}) h += "property " + pos_type + " " + axis + "\n";
  for (const auto& [name, values] : fields) {
    if (!values || values->size() != n) {
      throw Error("write", path,
                  "label field '" + name + "' has " + std::to_string(values ? values->size() : 0) +
                      " values for " + std::to_string(n) + " points");
    }
    h += "property int " + std::string(kLabelPrefix) + PlyName(name) + "\n";
  }
  h += "end_header\n";
  const size_t stride = (doubles ? 24 : 12) + 4 * fields.size();
  WriteFileAtomically(path, "write", [&](std::ostream& out) {
    out.write(h.data(), static_cast<std::streamsize>(h.size()));
    WriteRecords(out, n, stride, [&](size_t i, uint8_t* d) {
      for (int a = 0; a < 3; ++a) {
        if (doubles) {
          StoreLE(d, points[i][a]);
          d += 8;
        } else {
          StoreLE(d, formats_internal::ToFloat(points[i][a]));
          d += 4;
        }
      }
      for (const auto& f : fields) {
        StoreLE(d, (*f.second)[i]);
        d += 4;
      }
    });
  });
}

}  // namespace scan2bim
