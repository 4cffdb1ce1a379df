// E57 (ASTM E2807) reader: every data3D scan, transformed by its pose into the
// file frame, merged into one cloud with one sensor origin per scan (the pose
// translation) and int field "station" = scan index. Streams packet by packet
// (e57_stream.h); images2D are ignored.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>

#include "internal/columns.h"
#include "internal/e57_pages.h"
#include "internal/e57_stream.h"
#include "internal/e57_xml.h"
#include "internal/readers.h"
#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

enum Role {
  kX,
  kY,
  kZ,
  kRange,
  kAzimuth,
  kElevation,
  kCartInvalid,
  kSphInvalid,
  kRed,
  kGreen,
  kBlue,
  kColorInvalid,
  kIntensity,
  kIntensityInvalid,
  kRow,
  kColumn,
  kNormalX,
  kNormalY,
  kNormalZ,
  kNumRoles
};

int RoleOf(const std::string& name) {
  static const char* const kNames[kNumRoles] = {"cartesianX",
                                                "cartesianY",
                                                "cartesianZ",
                                                "sphericalRange",
                                                "sphericalAzimuth",
                                                "sphericalElevation",
                                                "cartesianInvalidState",
                                                "sphericalInvalidState",
                                                "colorRed",
                                                "colorGreen",
                                                "colorBlue",
                                                "isColorInvalid",
                                                "intensity",
                                                "isIntensityInvalid",
                                                "rowIndex",
                                                "columnIndex",
                                                "normalX",
                                                "normalY",
                                                "normalZ"};
  // Normals come from the surface-normals extension, under its prefix.
  const size_t colon = name.find(':');
  const std::string local = colon == std::string::npos ? name : name.substr(colon + 1);
  for (int r = 0; r < kNumRoles; ++r) {
    const bool extension = r >= kNormalX;
    if ((extension ? local : name) == kNames[r]) return r;
  }
  return -1;
}

// Where each role's column is in a scan's prototype (-1: absent).
struct ScanLayout {
  int col[kNumRoles];
  bool cartesian = false, color = false, normals = false;
  double color_min[3], color_span[3];
};

ScanLayout LayoutOf(const std::string& path, const E57Scan& scan, size_t index) {
  ScanLayout l;
  std::fill(std::begin(l.col), std::end(l.col), -1);
  for (size_t f = 0; f < scan.fields.size(); ++f) {
    const int r = RoleOf(scan.fields[f].name);
    if (r >= 0) l.col[r] = int(f);
  }
  l.cartesian = l.col[kX] >= 0 && l.col[kY] >= 0 && l.col[kZ] >= 0;
  const bool spherical = l.col[kRange] >= 0 && l.col[kAzimuth] >= 0 && l.col[kElevation] >= 0;
  if (!l.cartesian && !spherical && scan.record_count > 0) {
    throw Error("read", path,
                "E57 scan " + std::to_string(index) +
                    " has neither cartesianX/Y/Z nor sphericalRange/Azimuth/Elevation");
  }
  l.color = l.col[kRed] >= 0 && l.col[kGreen] >= 0 && l.col[kBlue] >= 0;
  l.normals = l.col[kNormalX] >= 0 && l.col[kNormalY] >= 0 && l.col[kNormalZ] >= 0;
  for (int c = 0; c < 3 && l.color; ++c) {
    // Colour limits: the scan's colorLimits, else the field's, else 8 bit / unit float.
    const E57Field& f = scan.fields[size_t(l.col[kRed + c])];
    double lo = 0, hi = f.kind == E57Field::Kind::kFloat ? 1.0 : 255.0;
    if (scan.has_color_limits && scan.color_max[c] > scan.color_min[c]) {
      lo = scan.color_min[c];
      hi = scan.color_max[c];
    } else if (f.has_limits && f.kind == E57Field::Kind::kFloat && f.float_max > f.float_min) {
      lo = f.float_min;
      hi = f.float_max;
    } else if (f.has_limits && f.kind != E57Field::Kind::kFloat && f.maximum > f.minimum) {
      lo = double(f.minimum) * f.scale + f.offset;
      hi = double(f.maximum) * f.scale + f.offset;
    }
    l.color_min[c] = lo;
    l.color_span[c] = hi - lo;
  }
  return l;
}

Eigen::Matrix4d PoseOf(const E57Scan& scan) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  const Eigen::Quaterniond q(scan.rotation[0], scan.rotation[1], scan.rotation[2],
                             scan.rotation[3]);
  m.topLeftCorner<3, 3>() = q.toRotationMatrix();
  m.topRightCorner<3, 1>() = scan.translation;
  return m;
}

// The attributes of the merged cloud (any scan has them; the others get zeros).
struct CloudAttrs {
  bool color = false, intensity = false, normals = false, row = false, column = false;
};

// Appends the valid points of one scan's batches to the cloud.
class ScanSink {
 public:
  ScanSink(PointCloud* cloud, const ScanLayout& layout, const CloudAttrs& attrs,
           const Eigen::Matrix4d& pose, int32_t index, bool* offset_set, size_t* invalid)
      : cloud_(cloud),
        l_(layout),
        a_(attrs),
        r_(pose.topLeftCorner<3, 3>()),
        t_(pose.topRightCorner<3, 1>()),
        index_(index),
        offset_set_(offset_set),
        invalid_(invalid),
        station_(cloud->int_fields["station"]) {
    if (a_.row) row_ = &cloud->int_fields["row"];
    if (a_.column) column_ = &cloud->int_fields["column"];
  }

  void operator()(size_t n, const std::vector<std::vector<double>>& c) {
    for (size_t i = 0; i < n; ++i) {
      auto at = [&](int role, double def) {
        return l_.col[role] >= 0 ? c[size_t(l_.col[role])][i] : def;
      };
      if (at(kCartInvalid, 0) != 0 || at(kSphInvalid, 0) != 0) {
        ++*invalid_;
        continue;
      }
      Eigen::Vector3d local;
      if (l_.cartesian) {
        local = {at(kX, 0), at(kY, 0), at(kZ, 0)};
      } else {
        const double r = at(kRange, 0), az = at(kAzimuth, 0), el = at(kElevation, 0);
        local = {r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
                 r * std::sin(el)};
      }
      const Eigen::Vector3d p = r_ * local + t_;
      if (!p.allFinite()) {
        ++cloud_->dropped_nonfinite;
        continue;
      }
      if (!*offset_set_) {
        cloud_->offset = ChooseOffset(p, p);
        *offset_set_ = true;
      }
      const Eigen::Vector3d q = p - cloud_->offset;
      cloud_->points.emplace_back(ToFloat(q.x()), ToFloat(q.y()), ToFloat(q.z()));
      cloud_->origin_index.push_back(index_);
      station_.push_back(index_);
      if (a_.color) {
        std::array<uint8_t, 3> rgb{0, 0, 0};
        for (int k = 0; k < 3 && l_.color && at(kColorInvalid, 0) == 0; ++k) {
          const double v = (at(kRed + k, 0) - l_.color_min[k]) / l_.color_span[k] * 255.0;
          rgb[size_t(k)] = uint8_t(std::clamp(std::lround(v), 0L, 255L));
        }
        cloud_->colors.push_back(rgb);
      }
      if (a_.intensity) {
        cloud_->intensity.push_back(at(kIntensityInvalid, 0) == 0 ? ToFloat(at(kIntensity, 0))
                                                                  : 0.f);
      }
      if (a_.normals) {
        const Eigen::Vector3d nrm(at(kNormalX, 0), at(kNormalY, 0), at(kNormalZ, 0));
        cloud_->normals.push_back((r_ * nrm).cast<float>());
      }
      if (row_) row_->push_back(int32_t(at(kRow, -1)));
      if (column_) column_->push_back(int32_t(at(kColumn, -1)));
    }
  }

 private:
  PointCloud* cloud_;
  const ScanLayout& l_;
  const CloudAttrs& a_;
  Eigen::Matrix3d r_;
  Eigen::Vector3d t_;
  int32_t index_;
  bool* offset_set_;
  size_t* invalid_;
  std::vector<int32_t>& station_;
  std::vector<int32_t>* row_ = nullptr;
  std::vector<int32_t>* column_ = nullptr;
};

std::vector<E57Scan> ReadScans(E57Pages* pages) {
  const E57Header& h = pages->header();
  if (h.xml_logical_length == 0 || h.xml_logical_length > pages->logical_size()) {
    throw Error("read", pages->path(),
                "invalid E57 XML length " + std::to_string(h.xml_logical_length));
  }
  std::string xml(h.xml_logical_length, '\0');
  pages->Read(pages->ToLogical(h.xml_physical_offset, "XML"), xml.size(),
              reinterpret_cast<uint8_t*>(xml.data()));
  std::vector<E57Scan> scans = ParseE57Xml(pages->path(), xml);
  if (scans.empty())
    throw Error("read", pages->path(), "E57 file has no data3D scans: empty cloud");
  return scans;
}

// Reserves the merged cloud's vectors once (bounded by what the file can hold).
void Reserve(const std::vector<E57Scan>& scans, const CloudAttrs& a, uint64_t logical_size,
             PointCloud* cloud) {
  uint64_t n = 0;
  for (const E57Scan& s : scans) {
    uint64_t bits = 0;
    for (const E57Field& f : s.fields) bits += uint64_t(f.bits);
    n += std::min(s.record_count, bits ? logical_size * 8 / bits : 0);
  }
  cloud->points.reserve(n);
  cloud->origin_index.reserve(n);
  cloud->int_fields["station"].reserve(n);
  if (a.row) cloud->int_fields["row"].reserve(n);
  if (a.column) cloud->int_fields["column"].reserve(n);
  if (a.color) cloud->colors.reserve(n);
  if (a.normals) cloud->normals.reserve(n);
  if (a.intensity) cloud->intensity.reserve(n);
}

}  // namespace

PointCloud ReadE57(const std::string& path) {
  E57Pages pages(path);
  const std::vector<E57Scan> scans = ReadScans(&pages);
  PointCloud cloud;
  cloud.format = "e57";
  std::vector<ScanLayout> layouts;
  CloudAttrs attrs;
  for (size_t k = 0; k < scans.size(); ++k) {
    layouts.push_back(LayoutOf(path, scans[k], k));
    const ScanLayout& l = layouts.back();
    attrs.color |= l.color;
    attrs.normals |= l.normals;
    attrs.intensity |= l.col[kIntensity] >= 0;
    attrs.row |= l.col[kRow] >= 0;
    attrs.column |= l.col[kColumn] >= 0;
    for (const E57Field& f : scans[k].fields)
      if (std::find(cloud.fields.begin(), cloud.fields.end(), f.name) == cloud.fields.end())
        cloud.fields.push_back(f.name);
  }
  Reserve(scans, attrs, pages.logical_size(), &cloud);

  bool offset_set = false;
  size_t invalid = 0, records = 0, no_pose = 0;
  for (size_t k = 0; k < scans.size(); ++k) {
    const E57Scan& scan = scans[k];
    const Eigen::Matrix4d pose = PoseOf(scan);
    const size_t before = cloud.size();
    ScanSink sink(&cloud, layouts[k], attrs, pose, int32_t(k), &offset_set, &invalid);
    DecodeE57Scan(&pages, scan, k, std::ref(sink));
    records += size_t(scan.record_count);
    no_pose += scan.has_pose ? 0 : 1;
    ScanInfo info;
    info.name = scan.name.empty() ? "scan " + std::to_string(k) : scan.name;
    info.points = cloud.size() - before;
    info.records = size_t(scan.record_count);
    info.pose = pose;
    for (const E57Field& f : scan.fields) info.fields.push_back(f.name);
    cloud.scans.push_back(std::move(info));
  }
  for (const ScanInfo& s : cloud.scans) {
    const Eigen::Vector3d t = s.pose.topRightCorner<3, 1>() - cloud.offset;
    cloud.sensor_origins.emplace_back(ToFloat(t.x()), ToFloat(t.y()), ToFloat(t.z()));
  }
  if (invalid > 0) {
    cloud.warnings.push_back(
        "dropped " + std::to_string(invalid) +
        " points marked invalid (cartesianInvalidState/sphericalInvalidState)");
  }
  if (no_pose > 0) {
    cloud.warnings.push_back(std::to_string(no_pose) + " of " + std::to_string(scans.size()) +
                             " scans have no pose: identity, sensor origin at the file origin");
  }
  if (cloud.empty() && cloud.dropped_nonfinite == 0) {
    throw Error("read", path,
                "E57 file holds no valid points (" + std::to_string(scans.size()) + " scans, " +
                    std::to_string(records) + " records, " + std::to_string(invalid) +
                    " invalid): empty cloud");
  }
  FinishCloud(path, &cloud);
  return cloud;
}

}  // namespace scan2bim::formats::internal
