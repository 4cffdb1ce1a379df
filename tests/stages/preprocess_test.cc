// The preprocess stage on generated clouds: voxel centroids and the map back
// to the input, statistical outliers removed while surface points stay, and
// normals oriented towards the sensor (real or virtual viewpoints).
#include "scan2bim/stages/preprocess.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "internal/surface_noise.h"
#include "kinect_test_util.h"
#include "scan2bim/core/error.h"

namespace scan2bim {
namespace {

// A bare 5 x 4 x 2.7 m room and a 0.8 m table, one laser station.
sim::Scene Room() {
  return sim::SceneFromJson(nlohmann::json::parse(R"({
    "name": "room", "wall_thickness_m": 0.2,
    "rooms": [{"name": "room", "polygon": [[0, 0], [5, 0], [5, 4], [0, 4]],
               "floor_z": 0.0, "ceiling_z": 2.7}],
    "boxes": [{"name": "table", "min": [3.0, 2.6, 0.0], "max": [4.2, 3.4, 0.8]}],
    "stations": [{"position": [2.2, 1.8, 1.4]}]})"));
}

PointCloud LaserScan(double step_deg) {
  sim::SimulateOptions o;
  o.tls_step_deg = step_deg;
  o.seed = 5;
  return sim::Simulate(Room(), o).cloud;
}

TEST(Preprocess, VoxelCentroidsAndInputMap) {
  // Four points in each of 3 x 3 x 3 cells of 2 cm at known offsets, in mm
  // and turned by 90 degrees about z: the frame maps them to metres first.
  PointCloud c;
  Frame frame;
  frame.scale = 0.001;
  frame.units = "mm";
  frame.rotation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double offsets[4][3] = {{2, 3, 4}, {6, 5, 4}, {14, 9, 12}, {18, 15, 16}};  // mm in a cell
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z)
        for (const auto& o : offsets) {
          const Eigen::Vector3d working(20.0 * x + o[0], 20.0 * y + o[1], 20.0 * z + o[2]);
          c.points.push_back((frame.rotation.transpose() * working).cast<float>());
        }
  PreprocessOptions o;
  o.outlier_k = 0;
  o.viewpoints.virtual_viewpoints = false;
  const WorkingCloud wc = Preprocess(c, frame, o);
  ASSERT_EQ(wc.size(), 27u);
  ASSERT_EQ(wc.of_input.size(), c.size());
  EXPECT_EQ(wc.normals.size(), wc.size());
  std::map<int32_t, int> members;
  for (size_t i = 0; i < c.size(); ++i) {
    ASSERT_GE(wc.of_input[i], 0);
    ++members[wc.of_input[i]];
    // Every point of a cell maps to the cell's centroid: offset (10, 8, 9) mm.
    const Eigen::Vector3d p = frame.ToWorking(c.points[i].cast<double>());
    const Eigen::Vector3d cell = (p / 0.02).array().floor().matrix() * 0.02;
    const Eigen::Vector3d centroid = cell + Eigen::Vector3d(0.010, 0.008, 0.009);
    EXPECT_LT((wc.points[wc.of_input[i]].cast<double>() - centroid).norm(), 1e-6) << i;
  }
  for (const auto& [cell, n] : members) EXPECT_EQ(n, 4) << cell;
}

// Isolated points in the room's air (a "flying pixel" or dust cloud) go; the
// scanned surfaces stay.
TEST(Preprocess, OutliersRemovedSurfacesKept) {
  const PointCloud clean = LaserScan(0.7);
  PointCloud c = clean;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(0.4, 4.6), y(0.4, 3.6), z(0.9, 2.3);
  const size_t outliers = 300;
  for (size_t i = 0; i < outliers; ++i) {
    c.points.emplace_back(x(rng), y(rng), z(rng));
    if (!c.origin_index.empty()) c.origin_index.push_back(0);
  }
  for (auto& [name, v] : c.int_fields) v.resize(c.size(), -1);
  PreprocessOptions o;
  const WorkingCloud wc = Preprocess(c, Frame(), o);
  o.outlier_k = 0;
  const WorkingCloud all = Preprocess(clean, Frame(), o);
  size_t removed_outliers = 0, removed_surface = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const bool removed = wc.of_input[i] < 0;
    (i >= clean.size() ? removed_outliers : removed_surface) += removed;
  }
  std::printf(
      "%zu input points, %zu voxels without removal, %zu kept; outliers removed %zu/%zu, "
      "surface points removed %zu\n",
      clean.size(), all.size(), wc.size(), removed_outliers, outliers, removed_surface);
  EXPECT_EQ(removed_outliers, outliers);
  EXPECT_LT(static_cast<double>(removed_surface), 0.005 * clean.size());
  EXPECT_GE(wc.size() + all.size() / 200, all.size());
}

struct Facing {
  double inward = 0;   // share of normals within 10 deg of the room side
  double outward = 0;  // ... within 10 deg of the opposite (flipped)
};

// Per true surface class, how its working points' normals face.
std::map<PointClass, Facing> InwardShare(const PointCloud& input, const WorkingCloud& wc,
                                         const Eigen::Matrix3d& to_scene) {
  std::vector<int32_t> cls(wc.size(), -1);
  const auto& truth = input.int_fields.at("class");
  for (size_t i = 0; i < input.size(); ++i)
    if (wc.of_input[i] >= 0) cls[wc.of_input[i]] = truth[i];
  struct Count {
    size_t inward = 0, outward = 0, all = 0;
  };
  std::map<PointClass, Count> counts;
  const double cos10 = std::cos(10 * M_PI / 180);
  for (size_t k = 0; k < wc.size(); ++k) {
    const Eigen::Vector3d p = to_scene * wc.points[k].cast<double>();
    const Eigen::Vector3d n = to_scene * wc.normals[k].cast<double>();
    Eigen::Vector3d inward;
    const PointClass c = static_cast<PointClass>(cls[k]);
    if (c == PointClass::kFloor) {
      inward = Eigen::Vector3d::UnitZ();
    } else if (c == PointClass::kCeiling) {
      inward = -Eigen::Vector3d::UnitZ();
    } else if (c == PointClass::kWall) {
      // The nearest wall face of the 5 x 4 room.
      const double d[4] = {p.x(), 5 - p.x(), p.y(), 4 - p.y()};
      const int w = static_cast<int>(std::min_element(d, d + 4) - d);
      const Eigen::Vector3d faces[4] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(),
                                        Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY()};
      inward = faces[w];
    } else {
      continue;
    }
    Count& count = counts[c];
    ++count.all;
    count.inward += n.dot(inward) > cos10;
    count.outward += n.dot(inward) < -cos10;
  }
  std::map<PointClass, Facing> share;
  for (const auto& [c, n] : counts)
    share[c] = {double(n.inward) / double(n.all), double(n.outward) / double(n.all)};
  return share;
}

// Nearly every surface normal faces the room; the rest are mostly tilted
// (voxels at the room's edges, where two surfaces meet), at most
// `max_outward` of them flipped.
void ExpectFacing(const std::map<PointClass, Facing>& share, double max_outward) {
  for (const auto& [cls, f] : share)
    std::printf("class %d: %.4f inward, %.4f outward\n", int(cls), f.inward, f.outward);
  for (PointClass c : {PointClass::kFloor, PointClass::kCeiling, PointClass::kWall}) {
    EXPECT_GT(share.at(c).inward, 0.95) << int(c);
    EXPECT_LT(share.at(c).outward, max_outward) << int(c);
  }
}

TEST(Preprocess, NormalsFaceTheStation) {
  const PointCloud c = LaserScan(0.7);
  const WorkingCloud wc = Preprocess(c, Frame(), PreprocessOptions());
  EXPECT_FALSE(wc.virtual_origins);
  ASSERT_EQ(wc.sensor_origins.size(), 1u);
  EXPECT_LT((wc.sensor_origins[0].cast<double>() - Eigen::Vector3d(2.2, 1.8, 1.4)).norm(), 1e-5);
  ExpectFacing(InwardShare(c, wc, Eigen::Matrix3d::Identity()), 0.001);
}

// Without sensor origins, virtual viewpoints in the room's free space orient
// the normals the same way.
TEST(Preprocess, NormalsWithoutOriginsFaceTheRoom) {
  const double yaw = 33;
  const Eigen::Vector3d shift(10, -4, 2);
  const PointCloud bare = testing::Bare(LaserScan(0.7), yaw, shift);
  Frame frame;
  frame.translation = -shift;  // the working frame keeps the file's rotation
  const WorkingCloud wc = Preprocess(bare, frame, PreprocessOptions());
  EXPECT_TRUE(wc.virtual_origins);
  EXPECT_GE(wc.sensor_origins.size(), 1u);
  const Eigen::Matrix3d to_scene =
      Eigen::AngleAxisd(-yaw * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // 1% of the floor voxels (seed 5) face down: the virtual viewpoints do not
  // see all of the floor around the table.
  ExpectFacing(InwardShare(bare, wc, to_scene), 0.015);
}

TEST(Preprocess, OptionsCheck) {
  PreprocessOptions o;
  EXPECT_NO_THROW(o.Check());
  o.voxel_size_m = 0;
  EXPECT_THROW(o.Check(), Error);
  o = PreprocessOptions();
  o.outlier_k = -1;
  EXPECT_THROW(o.Check(), Error);
  o = PreprocessOptions();
  o.normal_k = 2;
  EXPECT_THROW(o.Check(), Error);
  // Fewer than 3 voxels left is an error naming the stage, not a crash.
  PointCloud tiny;
  for (int i = 0; i < 20; ++i) tiny.points.emplace_back(0.001f * i, 0, 0);
  EXPECT_THROW(Preprocess(tiny, Frame(), PreprocessOptions()), Error);
}

}  // namespace
}  // namespace scan2bim

namespace scan2bim {
namespace {

// Two rooms either side of an 8 cm partition, scanned at 1 deg from a
// station in each: the k nearest neighbours of a partition point reach the
// other face. Share of the partition's working points whose normal lies
// within 15 deg of the wall's normal (either sign); `facing` gets the share
// of them whose normal also faces the room its face looks into.
double PartitionNormalShare(bool origins, double refit_min_curvature, double* facing = nullptr) {
  const sim::Scene scene = sim::SceneFromJson(nlohmann::json::parse(R"({
    "name": "partition", "wall_thickness_m": 0.08,
    "rooms": [{"name": "a", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]],
               "floor_z": 0.0, "ceiling_z": 2.6},
              {"name": "b", "polygon": [[4.08, 0], [8, 0], [8, 4], [4.08, 4]],
               "floor_z": 0.0, "ceiling_z": 2.6}],
    "stations": [{"position": [1.5, 2.0, 1.4]}, {"position": [6.5, 2.0, 1.4]}]})"));
  sim::SimulateOptions so;
  so.tls_step_deg = 1.0;
  so.seed = 3;
  PointCloud c = sim::Simulate(scene, so).cloud;
  if (!origins) {
    c.sensor_origins.clear();
    c.origin_index.clear();
  }
  PreprocessOptions o;
  o.refit_min_curvature = refit_min_curvature;
  const WorkingCloud wc = Preprocess(c, Frame(), o);
  size_t n = 0, good = 0, faces = 0;
  for (size_t k = 0; k < wc.size(); ++k) {
    const Eigen::Vector3f& p = wc.points[k];
    if (p.x() < 3.98 || p.x() > 4.10 || p.y() < 0.3 || p.y() > 3.7 || p.z() < 0.3 || p.z() > 2.3)
      continue;
    ++n;
    const bool along = std::abs(wc.normals[k].x()) > std::cos(15 * M_PI / 180);
    good += along;
    faces += along && (p.x() < 4.04f ? -1.f : 1.f) * wc.normals[k].x() > 0;  // face x=4 looks to -x
  }
  if (facing) *facing = good ? static_cast<double>(faces) / good : 0.0;
  return n ? static_cast<double>(good) / n : 0.0;
}

TEST(Preprocess, ThinWallSeenFromBothSidesKeepsItsNormals) {
  for (bool origins : {true, false}) {
    const double off = PartitionNormalShare(origins, 0.0);
    double facing = 0;
    const double on =
        PartitionNormalShare(origins, PreprocessOptions().refit_min_curvature, &facing);
    std::printf(
        "%s origins: partition normals within 15 deg: %.3f without refit, %.3f with (%.3f of "
        "them facing their room)\n",
        origins ? "with" : "without", off, on, facing);
    // Without origins the split by sensor finds one side only (virtual
    // viewpoints see through the thin wall); the split by sheets refits the
    // rest (before it: 0.41 -> 0.41), and lines of sight stopping at the
    // near face orient them (measured 0.95, 0.91 facing their room; 0.48
    // when lines of sight pass the near face within its cell).
    EXPECT_GE(on, 0.9);
    EXPECT_GT(on, off + 0.3);
    EXPECT_GE(facing, 0.85);
  }
}

}  // namespace
}  // namespace scan2bim

namespace scan2bim {
namespace {

// A Kinect sweep of a 9 x 6 m hall samples its far floor and ceiling 5-10 cm
// apart at the 4.5 m range limit, and the outlier removal drops some of those
// voxels: their points are linked to a kept voxel of the same surface (for
// the labels), while points in the room's air are linked to none.
TEST(Preprocess, SparseFarSurfacePointsLinkToTheirSurface) {
  const sim::Scene hall = sim::SceneFromJson(nlohmann::json::parse(R"({
    "name": "hall", "wall_thickness_m": 0.2,
    "rooms": [{"name": "hall", "polygon": [[0, 0], [9, 0], [9, 6], [0, 6]],
               "floor_z": 0.0, "ceiling_z": 2.7}],
    "stations": [{"position": [3.0, 3.0, 1.4]}]})"));
  PointCloud c = testing::Bare(testing::KinectSweeps(hall, 4, 8), 0, Eigen::Vector3d::Zero());
  c.organized_width = c.organized_height = 0;  // merged frames, as a bare x y z file
  const size_t surface = c.size();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(0.5, 8.5), y(0.5, 5.5), z(0.9, 2.0);
  const size_t air = 50;
  for (size_t i = 0; i < air; ++i) c.points.emplace_back(x(rng), y(rng), z(rng));
  for (auto& [name, v] : c.int_fields) v.resize(c.size(), -1);
  const WorkingCloud wc = Preprocess(c, Frame(), PreprocessOptions());
  ASSERT_EQ(wc.near_of_removed.size(), c.size());
  const auto& truth = c.int_fields.at("class");
  size_t dropped = 0, linked = 0, on_surface = 0, air_dropped = 0, air_linked = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    if (wc.of_input[i] >= 0) continue;
    const int32_t k = wc.near_of_removed[i];
    if (i >= surface) {
      ++air_dropped;
      air_linked += k >= 0;
      continue;
    }
    const bool floor = truth[i] == static_cast<int32_t>(PointClass::kFloor);
    if (!floor && truth[i] != static_cast<int32_t>(PointClass::kCeiling)) continue;
    ++dropped;
    if (k < 0) continue;
    ++linked;
    on_surface += std::abs(wc.points[k].z() - (floor ? 0.0 : 2.7)) < 0.1;
  }
  std::printf(
      "floor/ceiling points dropped %zu, linked %zu (%zu to their surface); air points dropped "
      "%zu, linked %zu\n",
      dropped, linked, on_surface, air_dropped, air_linked);
  ASSERT_GT(dropped, 100u);
  EXPECT_EQ(air_dropped, air);
  EXPECT_GT(linked, 0.8 * dropped);
  EXPECT_GT(on_surface, 0.98 * linked);
  EXPECT_EQ(air_linked, 0u);
}

// Surface noise of the apartment sample's working cloud without origins:
// a TLS scan against Kinect sweeps read as bare points (no frames to tell the
// sensor). Virtual lines of sight stop at thin layers only under 3 mm.
TEST(Preprocess, SurfaceNoiseTellsLaserScansFromDepthSweeps) {
  const sim::Scene scene = testing::Sample("apartment");
  sim::SimulateOptions so;
  so.tls_step_deg = 1.0;
  so.seed = 2;
  PointCloud tls = sim::Simulate(scene, so).cloud;
  PointCloud kinect = testing::KinectSweeps(scene, 2, 8);
  double noise[2];
  int k = 0;
  for (PointCloud* c : {&tls, &kinect}) {
    c->sensor_origins.clear();
    c->origin_index.clear();
    c->organized_width = c->organized_height = 0;  // as a bare x y z file
    noise[k++] = stages::internal::SurfaceNoiseM(Preprocess(*c, Frame(), PreprocessOptions()));
  }
  std::printf("surface noise: TLS %.2f mm, Kinect sweeps %.2f mm\n", noise[0] * 1e3,
              noise[1] * 1e3);
  EXPECT_GT(noise[0], 0.0);
  EXPECT_LT(noise[0], 0.003);
  EXPECT_GT(noise[1], 0.003);
}

}  // namespace
}  // namespace scan2bim
