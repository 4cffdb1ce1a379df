// Binary little-endian PLY writers: the full cloud (readable back exactly by
// ReadPly) and the labels.ply output contract.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <ostream>

#include "internal/bytes.h"
#include "internal/columns.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/formats/write_ply.h"

namespace scan2bim {
namespace {

using formats::internal::StoreLE;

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

namespace {

// What WritePointCloudPly writes for a cloud: the header and the record layout.
struct CloudLayout {
  bool doubles = false, normals = false, colors = false, intensity = false, stations = false;
  std::vector<std::string> int_names;  // int_fields keys, in file order (station last)
  size_t stride = 0;
  std::string header_head;  // up to "element vertex "
  std::string header_tail;  // the properties and end_header
};

CloudLayout LayoutOf(const PointCloud& cloud, size_t n) {
  CloudLayout l;
  l.stations = !cloud.origin_index.empty();
  std::vector<std::string> names;
  for (const auto& [name, values] : cloud.int_fields) {
    if (values.size() != n) continue;
    if (l.stations && name == "station") continue;  // origin_index is written as `station`
    l.int_names.push_back(name);
    names.push_back(PlyName(name));
  }
  if (l.stations) names.push_back("station");
  l.doubles = !cloud.offset.isZero();
  l.normals = cloud.has_normals();
  l.colors = cloud.has_colors();
  l.intensity = !cloud.intensity.empty();
  std::string h = "ply\nformat binary_little_endian 1.0\ncomment scan2bim point cloud\n";
  if (l.doubles) {
    h += "comment scan2bim offset " + Number(cloud.offset.x()) + " " + Number(cloud.offset.y()) +
         " " + Number(cloud.offset.z()) + "\n";
  }
  for (const auto& o : cloud.sensor_origins) {
    Eigen::Vector3d p = o.cast<double>() + cloud.offset;  // in file coordinates
    h += "comment scan2bim sensor_origin " + Number(p.x()) + " " + Number(p.y()) + " " +
         Number(p.z()) + "\n";
  }
  l.header_head = h + "element vertex ";
  h = "\n";
  const char* pos_type = l.doubles ? "double" : "float";
  for (const char* axis : {"x", "y", "z"})
    h += std::string("property ") + pos_type + " " + axis + "\n";
  if (l.normals) h += "property float nx\nproperty float ny\nproperty float nz\n";
  if (l.colors) h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (l.intensity) h += "property float intensity\n";
  for (const auto& f : names) h += "property int " + f + "\n";
  l.header_tail = h + "end_header\n";
  l.stride = (l.doubles ? 24 : 12) + (l.normals ? 12 : 0) + (l.colors ? 3 : 0) +
             (l.intensity ? 4 : 0) + 4 * names.size();
  return l;
}

// The int columns of `cloud` in the layout's order (station last).
std::vector<const std::vector<int32_t>*> IntColumns(const CloudLayout& l, const PointCloud& cloud,
                                                    const std::string& path) {
  std::vector<const std::vector<int32_t>*> out;
  for (const auto& name : l.int_names) {
    auto it = cloud.int_fields.find(name);
    if (it == cloud.int_fields.end())
      throw Error("write", path, "a chunk lacks the int field '" + name + "'");
    out.push_back(&it->second);
  }
  if (l.stations) out.push_back(&cloud.origin_index);
  return out;
}

void FillRecord(const CloudLayout& l, const PointCloud& cloud,
                const std::vector<const std::vector<int32_t>*>& ints, size_t i, uint8_t* d) {
  const Eigen::Vector3f& p = cloud.points[i];
  for (int a = 0; a < 3; ++a) {
    if (l.doubles) {
      StoreLE(d, static_cast<double>(p[a]) + cloud.offset[a]);
      d += 8;
    } else {
      StoreLE(d, p[a]);
      d += 4;
    }
  }
  if (l.normals) {
    for (int a = 0; a < 3; ++a, d += 4) StoreLE(d, cloud.normals[i][a]);
  }
  if (l.colors) {
    std::memcpy(d, cloud.colors[i].data(), 3);
    d += 3;
  }
  if (l.intensity) {
    StoreLE(d, cloud.intensity[i]);
    d += 4;
  }
  for (const auto* f : ints) {
    StoreLE(d, (*f)[i]);
    d += 4;
  }
}

}  // namespace

void WritePointCloudPly(const std::string& path, const PointCloud& cloud) {
  const size_t n = cloud.size();
  CheckSize(path, "normals", cloud.normals.size(), n);
  CheckSize(path, "colors", cloud.colors.size(), n);
  CheckSize(path, "intensity", cloud.intensity.size(), n);
  CheckSize(path, "origin_index", cloud.origin_index.size(), n);
  for (const auto& [name, values] : cloud.int_fields)
    CheckSize(path, ("int field '" + name + "'").c_str(), values.size(), n);
  const CloudLayout l = LayoutOf(cloud, n);
  const std::string h = l.header_head + std::to_string(n) + l.header_tail;
  const auto ints = IntColumns(l, cloud, path);
  WriteFileAtomically(path, "write", [&](std::ostream& out) {
    out.write(h.data(), static_cast<std::streamsize>(h.size()));
    WriteRecords(out, n, l.stride, [&](size_t i, uint8_t* d) { FillRecord(l, cloud, ints, i, d); });
  });
}

struct PlyChunkWriter::Impl {
  std::string path, records_path;
  std::unique_ptr<ScratchFile> scratch;  // records_path, removed however the run ends
  CloudLayout layout;
  std::FILE* records = nullptr;
  std::vector<uint8_t> buf;
  size_t n = 0;
};

PlyChunkWriter::PlyChunkWriter(const std::string& path, const PointCloud& layout)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->scratch = std::make_unique<ScratchFile>(path + ".records");
  impl_->records_path = impl_->scratch->path();
  impl_->layout = LayoutOf(layout, layout.size());
  impl_->records = std::fopen(impl_->records_path.c_str(), "wb");
  if (!impl_->records) {
    throw Error("write", path,
                "cannot create " + impl_->records_path + ": " + std::strerror(errno));
  }
}

PlyChunkWriter::~PlyChunkWriter() {
  if (impl_->records) std::fclose(impl_->records);
}

size_t PlyChunkWriter::size() const { return impl_->n; }

void PlyChunkWriter::Append(const PointCloud& chunk, const std::vector<uint32_t>& rows) {
  Impl& w = *impl_;
  if (!w.records) throw Error("write", w.path, "append after Finish");
  const auto ints = IntColumns(w.layout, chunk, w.path);
  w.buf.resize(rows.size() * w.layout.stride);
  for (size_t j = 0; j < rows.size(); ++j)
    FillRecord(w.layout, chunk, ints, rows[j], w.buf.data() + j * w.layout.stride);
  if (std::fwrite(w.buf.data(), 1, w.buf.size(), w.records) != w.buf.size())
    throw Error("write", w.path, "cannot write " + w.records_path + ": " + std::strerror(errno));
  w.n += rows.size();
}

void PlyChunkWriter::Finish(const std::string& final_path) {
  Impl& w = *impl_;
  if (!final_path.empty()) w.path = final_path;
  if (!w.records) throw Error("write", w.path, "Finish called twice");
  const bool ok = std::fclose(w.records) == 0;
  w.records = nullptr;
  if (!ok) throw Error("write", w.path, "cannot write " + w.records_path);
  const std::string h = w.layout.header_head + std::to_string(w.n) + w.layout.header_tail;
  WriteFileAtomically(w.path, "write", [&](std::ostream& out) {
    out.write(h.data(), static_cast<std::streamsize>(h.size()));
    std::FILE* in = std::fopen(w.records_path.c_str(), "rb");
    if (!in) throw Error("write", w.path, "cannot reopen " + w.records_path);
    std::vector<char> block(1 << 20);
    size_t got;
    while ((got = std::fread(block.data(), 1, block.size(), in)) > 0)
      out.write(block.data(), static_cast<std::streamsize>(got));
    std::fclose(in);
  });
  w.scratch.reset();
}

void WriteLabelsPly(
    const std::string& path, const Positions& points,
    const std::vector<std::pair<std::string, const std::vector<int32_t>*>>& fields) {
  const size_t n = points.size();
  // Georeferenced coordinates (beyond 10 km) need doubles to keep millimetres.
  bool doubles = false;
  for (size_t i = 0; i < n && !doubles; ++i) doubles = points[i].cwiseAbs().maxCoeff() > 1e4;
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
      const Eigen::Vector3d p = points[i];
      for (int a = 0; a < 3; ++a) {
        if (doubles) {
          StoreLE(d, p[a]);
          d += 8;
        } else {
          StoreLE(d, formats::internal::ToFloat(p[a]));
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
