// scan2bim register / capture end to end: output files, exit codes, the
// recorded-frame source and libfreenect's fake device.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "formats/e57_test_writer.h"
#include "interrupt_util.h"
#include "scan2bim/formats/kinect_source.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/registration/sweep.h"
#include "scan2bim/sim/kinect_frames.h"
#include "scan2bim/sim/simulate.h"
#include "test_util.h"

namespace scan2bim {
namespace {

namespace fs = std::filesystem;

int RunCli(const std::string& args, const std::string& log, const std::string& env = "") {
  const std::string cmd =
      env + " " + std::string(SCAN2BIM_BINARY) + " " + args + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

sim::Scene Room(const Eigen::Vector3d& station) {
  sim::Scene s;
  sim::SceneRoom r;
  r.name = "room";
  r.polygon = {{0, 0}, {6, 0}, {6, 4}, {2.5, 4}, {2.5, 5}, {0, 5}};
  r.ceiling_z = 2.6;
  s.rooms.push_back(r);
  sim::SceneBox table;
  table.min = {3.5, 1.0, 0.0};
  table.max = {4.7, 1.8, 0.75};
  s.boxes.push_back(table);
  sim::SceneStation st;
  st.position = station;
  st.kinect_pan_deg = {0};
  s.stations.push_back(st);
  return s;
}

PointCloud Tls(const sim::Scene& scene, uint64_t seed) {
  sim::SimulateOptions o;
  o.tls_step_deg = 0.5;
  o.seed = seed;
  return sim::Simulate(scene, o).cloud;
}

// An interrupted `register` publishes its three files together or not at all:
// SIGTERM once it writes leaves nothing; SIGKILL leaves only temporaries,
// which the next run into the directory removes.
TEST(RegisterCli, InterruptedRunPublishesAllOrNothing) {
  const std::string dir = testing::TempDir("reg_cli_interrupt");
  WritePointCloudPly(dir + "/a.ply", Tls(Room({1.5, 1.5, 1.5}), 1));
  WritePointCloudPly(dir + "/b.ply", Tls(Room({4.5, 2.8, 1.4}), 2));
  const std::vector<std::string> args = {"register", dir + "/a.ply", dir + "/b.ply", "-o"};
  auto run = [&](const std::string& out) {
    std::vector<std::string> a = args;
    a.push_back(out);
    return testing::StartCli(a);
  };
  // Waits; returns how many outputs were published (0 or 3 are the valid counts).
  auto finish = [](pid_t pid, const std::string& out, int* status) {
    EXPECT_EQ(waitpid(pid, status, 0), pid);
    int present = 0;
    for (const char* f : {"registration.json", "transforms.json", "merged.ply"})
      present += fs::exists(out + "/" + f);
    return present;
  };
  for (int sig : {SIGTERM, SIGKILL}) {
    const std::string out = dir + "/out" + std::to_string(sig);
    const pid_t pid = run(out);
    testing::WaitUntilWriting(pid, out);
    kill(pid, sig);
    int status = 0;
    const int present = finish(pid, out, &status);
    if (WIFSIGNALED(status)) {
      EXPECT_EQ(WTERMSIG(status), sig);
      EXPECT_EQ(present, 0) << "partial result in " << out;
      EXPECT_EQ(testing::HasTemporary(out), sig == SIGKILL) << out;
    } else {
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
      EXPECT_EQ(present, 3);
    }
    if (sig != SIGKILL) continue;
    // A run into the same directory completes and removes the killed run's temporaries.
    const pid_t again = run(out);
    EXPECT_EQ(finish(again, out, &status), 3);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
    EXPECT_FALSE(testing::HasTemporary(out)) << out;
  }
}

TEST(RegisterCli, TwoStationsAutomatic) {
  const std::string dir = testing::TempDir("reg_cli_auto");
  PointCloud a = Tls(Room({1.5, 1.5, 1.5}), 1), b = Tls(Room({4.5, 2.8, 1.4}), 2);
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  M.topRightCorner<3, 1>() = Eigen::Vector3d(3.0, -2.0, 0.4);
  for (auto& p : b.points)
    p = (M.topLeftCorner<3, 3>() * p.cast<double>() + M.topRightCorner<3, 1>()).cast<float>();
  for (auto& p : b.sensor_origins)
    p = (M.topLeftCorner<3, 3>() * p.cast<double>() + M.topRightCorner<3, 1>()).cast<float>();
  WritePointCloudPly(dir + "/a.ply", a);
  WritePointCloudPly(dir + "/b.ply", b);
  const std::string log = dir + "/log.txt";
  ASSERT_EQ(RunCli("register " + dir + "/a.ply " + dir + "/b.ply -o " + dir + "/out", log), 0)
      << Slurp(log);
  const auto tj = nlohmann::json::parse(Slurp(dir + "/out/transforms.json"));
  ASSERT_EQ(tj["transforms"].size(), 2u);
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = tj["transforms"][1][r][c].get<double>();
  const Eigen::Matrix4d truth = M.inverse();
  EXPECT_LT((T.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm(), 0.01);
  EXPECT_LT(Eigen::AngleAxisd(
                Eigen::Matrix3d(T.topLeftCorner<3, 3>().transpose() * truth.topLeftCorner<3, 3>()))
                    .angle() *
                180 / M_PI,
            0.2);
  const auto rj = nlohmann::json::parse(Slurp(dir + "/out/registration.json"));
  EXPECT_TRUE(rj["ok"].get<bool>());
  EXPECT_GT(rj["pairs"][0]["overlap"].get<double>(), 0.3);
  const PointCloud merged = ReadPointCloud(dir + "/out/merged.ply");
  EXPECT_EQ(merged.size(), a.size() + b.size());
  ASSERT_EQ(merged.sensor_origins.size(), 2u);  // `station` indexes them
  EXPECT_EQ(merged.origin_index.back(), 1);
  EXPECT_LT((merged.sensor_origins[1] - Eigen::Vector3f(4.5f, 2.8f, 1.4f)).norm(), 0.01);
}

// One E57 with two scans (poses = the true stations): its scans are the inputs
// and registration keeps them where the poses put them.
TEST(RegisterCli, MultiScanE57AsStations) {
  const std::string dir = testing::TempDir("reg_cli_e57");
  std::vector<testing::E57TestScan> scans;
  for (const Eigen::Vector3d& st :
       {Eigen::Vector3d(1.5, 1.5, 1.5), Eigen::Vector3d(4.5, 2.8, 1.4)}) {
    const PointCloud c = Tls(Room(st), scans.size() + 1);
    std::vector<double> x, y, z;
    for (const auto& p : c.points) {
      x.push_back(p.x() - st.x());
      y.push_back(p.y() - st.y());
      z.push_back(p.z() - st.z());
    }
    testing::E57TestScan s;
    s.name = "station " + std::to_string(scans.size());
    s.translation = st;
    s.fields = {testing::FloatField("cartesianX", x, true),
                testing::FloatField("cartesianY", y, true),
                testing::FloatField("cartesianZ", z, true)};
    scans.push_back(s);
  }
  testing::E57TestWriter().Write(dir + "/scans.e57", scans);
  const std::string log = dir + "/log.txt";
  ASSERT_EQ(RunCli("register " + dir + "/scans.e57 -o " + dir + "/out", log), 0) << Slurp(log);
  const auto tj = nlohmann::json::parse(Slurp(dir + "/out/transforms.json"));
  ASSERT_EQ(tj["transforms"].size(), 2u);
  EXPECT_EQ(tj["inputs"][1].get<std::string>(), dir + "/scans.e57#1");
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = tj["transforms"][1][r][c].get<double>();
  EXPECT_LT(T.block(0, 3, 3, 1).norm(), 0.01);
  EXPECT_LT((T.block(0, 0, 3, 3) - Eigen::Matrix3d::Identity()).norm(), 0.005);
  const PointCloud merged = ReadPointCloud(dir + "/out/merged.ply");
  ASSERT_EQ(merged.sensor_origins.size(), 2u);
  EXPECT_LT((merged.sensor_origins[1] - Eigen::Vector3f(4.5f, 2.8f, 1.4f)).norm(), 0.01);
}

TEST(RegisterCli, NoOverlapIsAnError) {
  const std::string dir = testing::TempDir("reg_cli_fail");
  sim::Scene corridor;
  sim::SceneRoom r;
  r.polygon = {{0, 0}, {12, 0}, {12, 1.6}, {0, 1.6}};
  r.ceiling_z = 2.4;
  corridor.rooms.push_back(r);
  sim::SceneStation st;
  st.position = {3, 0.8, 1.5};
  corridor.stations.push_back(st);
  WritePointCloudPly(dir + "/a.ply", Tls(Room({1.5, 1.5, 1.5}), 1));
  WritePointCloudPly(dir + "/b.ply", Tls(corridor, 2));
  const std::string log = dir + "/log.txt";
  EXPECT_NE(RunCli("register " + dir + "/a.ply " + dir + "/b.ply -o " + dir + "/out", log), 0);
  EXPECT_NE(Slurp(log).find("registration failed: overlap"), std::string::npos) << Slurp(log);
  EXPECT_TRUE(fs::exists(dir + "/out/registration.json"));
  EXPECT_FALSE(fs::exists(dir + "/out/transforms.json"));
}

// Camera-frame captures of a simulated sweep, as files plus a sweep list.
struct Sweep {
  std::vector<sim::KinectFrame> frames;
  sim::SimulateOptions options;
};
Sweep SimSweep(int stride) {
  Sweep s;
  s.options.sensor = "kinect";
  s.options.kinect_pixel_stride = stride;
  s.options.kinect_noise_coeff = 0;
  s.frames = sim::SimulateKinectFrames(Room({2.0, 2.0, 1.3}), s.options, 0);
  return s;
}

TEST(RegisterCli, SweepListOfClouds) {
  const std::string dir = testing::TempDir("reg_cli_sweep");
  const Sweep s = SimSweep(8);
  nlohmann::json list = nlohmann::json::array();
  size_t total = 0;
  for (const auto& f : s.frames) {
    const std::string name = "t" + std::to_string(static_cast<int>(f.tilt_deg)) + ".ply";
    WritePointCloudPly(dir + "/" + name, f.cloud);
    list.push_back({{"file", name}, {"tilt_deg", f.tilt_deg}, {"pan_deg", f.pan_deg}});
    total += f.cloud.size();
  }
  std::ofstream(dir + "/sweep.json") << list.dump();
  const std::string log = dir + "/log.txt";
  ASSERT_EQ(RunCli("register --sweep " + dir + "/sweep.json -o " + dir + "/out", log), 0)
      << Slurp(log);
  const PointCloud merged = ReadPointCloud(dir + "/out/merged.ply");
  EXPECT_EQ(merged.size(), total);
}

// Composed capture vs the exact camera-frame clouds composed with the true poses.
void ExpectCaptureMatches(const std::string& out, const Sweep& s) {
  const PointCloud got = ReadPointCloud(out + "/merged.ply");
  size_t total = 0;
  for (const auto& f : s.frames) total += f.cloud.size();
  EXPECT_NEAR(static_cast<double>(got.size()) / total, 1.0, 0.02);
  // Nearest truth point per composed point, via a coarse check on a sample.
  std::vector<Eigen::Vector3f> truth;
  const Eigen::Matrix4d to_ref = s.frames[3].camera_to_scene.inverse();
  for (const auto& f : s.frames)
    for (const auto& p : f.cloud.points) {
      const Eigen::Matrix4d T = to_ref * f.camera_to_scene;
      truth.push_back(
          (T.topLeftCorner<3, 3>() * p.cast<double>() + T.topRightCorner<3, 1>()).cast<float>());
    }
  // Same pixel order; quantisation of the 11-bit disparity is the only error.
  size_t within = 0;
  for (size_t i = 0; i < std::min(got.size(), truth.size()); ++i) {
    const double z = truth[i].norm();
    within += (got.points[i] - truth[i]).norm() < 0.5 * 0.0031 * z * z + 0.005;
  }
  EXPECT_GT(static_cast<double>(within) / truth.size(), 0.97);
}

TEST(CaptureCli, RecordingAndFakeDevice) {
  const std::string dir = testing::TempDir("capture_cli");
  const Sweep s = SimSweep(4);
  std::vector<DepthImage> imgs;
  for (const auto& f : s.frames) imgs.push_back({640, 480, f.depth_mm});
  WriteRecording(dir + "/rec", imgs);
  std::ofstream(dir + "/k.json") << R"({"fx": 525, "fy": 525, "cx": 319.5, "cy": 239.5})";
  const std::string common = " --capture-skip-frames 0 --intrinsics " + dir +
                             "/k.json --sweep-tilt-axis-m " +
                             std::to_string(s.options.kinect_tilt_axis_m);
  const std::string log = dir + "/log.txt";
  ASSERT_EQ(RunCli("capture --recording " + dir + "/rec -o " + dir + "/out" + common, log), 0)
      << Slurp(log);
  ExpectCaptureMatches(dir + "/out", s);
  EXPECT_TRUE(fs::exists(dir + "/out/frames/tilt_+30.png"));
  // Recompose from the saved frames with register --sweep.
  ASSERT_EQ(
      RunCli("register --sweep " + dir + "/out/sweep.json --intrinsics " + dir + "/k.json -o " +
                 dir + "/re --sweep-tilt-axis-m " + std::to_string(s.options.kinect_tilt_axis_m),
             log),
      0)
      << Slurp(log);
  ExpectCaptureMatches(dir + "/re", s);
  // A recording that ends too early is a clear error.
  EXPECT_NE(
      RunCli("capture --recording " + dir + "/rec -o " + dir + "/o2 --capture-skip-frames 1", log),
      0);
  EXPECT_NE(Slurp(log).find("recording ended"), std::string::npos) << Slurp(log);

  const std::string fake = "/usr/lib/x86_64-linux-gnu/fakenect";
  if (!KinectSupported()) {
    EXPECT_NE(RunCli("capture -o " + dir + "/o3", log), 0);
    EXPECT_NE(Slurp(log).find("no libfreenect"), std::string::npos) << Slurp(log);
    GTEST_SKIP() << "built without libfreenect";
  }
  if (fs::exists(fake + "/libfreenect.so.0.5")) {
    const std::string env = "LD_LIBRARY_PATH=" + fake + " FAKENECT_PATH=" + dir + "/rec";
    ASSERT_EQ(RunCli("capture -o " + dir + "/fake" + common, log, env), 0) << Slurp(log);
    ExpectCaptureMatches(dir + "/fake", s);
  }
  // The real library on a machine without a Kinect.
  if (!std::getenv("SCAN2BIM_KINECT_ATTACHED")) {
    EXPECT_NE(RunCli("capture -o " + dir + "/none", log), 0);
    EXPECT_NE(Slurp(log).find("no Kinect found"), std::string::npos) << Slurp(log);
  }
}

}  // namespace
}  // namespace scan2bim
