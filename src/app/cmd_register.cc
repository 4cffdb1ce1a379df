// scan2bim register: multi-station registration, Kinect sweep composition
// and depth-image conversion.
#include <Eigen/Geometry>
#include <iostream>

#include "cli_options.h"
#include "commands.h"
#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/log.h"
#include "scan2bim/core/options.h"
#include "scan2bim/formats/depth_image.h"
#include "scan2bim/formats/read_cloud.h"
#include "scan2bim/formats/write_ply.h"
#include "scan2bim/registration/register.h"
#include "scan2bim/registration/sweep.h"

namespace scan2bim::app {
namespace {

const char* kUsage =
    "A B [C ...] | SCANS.e57|.ptx -o OUTDIR [--pairs FILE] [options]\n"
    "       scan2bim register --sweep LIST -o OUTDIR [--sweep-tilt-axis-m M] [options]\n"
    "       scan2bim register --depth-to-cloud IMAGE -o OUT.ply [--intrinsics K.json]\n\n"
    "Registration writes OUTDIR/transforms.json (one row-major 4x4 matrix per input,\n"
    "mapping it into the first input's frame), OUTDIR/merged.ply (int 'station') and\n"
    "OUTDIR/registration.json (RMS, overlap, free-space conflict, confidence per\n"
    "pair). A single multi-scan input (E57, PTX) registers its scans as the stations\n"
    "(their poses applied: the transforms refine them).\n"
    "A pair below --reg-min-overlap, above --reg-max-rms-m or above\n"
    "--reg-max-conflict (points where the other scanner saw free space) fails:\n"
    "only registration.json is written and the exit code is 1.\n"
    "--pairs FILE: lines 'FROM TO xs ys zs xd yd zd', point (xs,ys,zs) of input FROM\n"
    "matching (xd,yd,zd) of input TO < FROM; >= 4 pairs per input; then ICP.\n"
    "--sweep LIST: JSON [{\"file\": F, \"tilt_deg\": T, \"pan_deg\": P}, ...] or text lines\n"
    "'FILE TILT_DEG [PAN_DEG]'; clouds in the Kinect optical frame (x right, y down,\n"
    "z forward), or depth images (.png/.pgm/.tif, mm) converted with the intrinsics;\n"
    "positive tilt looks up, positive pan turns left. Output in the 0/0 capture's frame.";

nlohmann::json RowMajor(const Eigen::Matrix4d& T) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows;
}

bool IsDepthImage(const std::string& path) {
  const size_t dot = path.rfind('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "png" || ext == "pgm" || ext == "tif" || ext == "tiff";
}

// The scans of a multi-scan file (one sensor origin each) as separate inputs,
// still in the file frame; their names are "PATH#k".
std::vector<PointCloud> SplitStations(const PointCloud& c, std::vector<std::string>* names) {
  std::vector<PointCloud> out(c.sensor_origins.size());
  const std::string path = names->front();
  names->clear();
  for (size_t k = 0; k < out.size(); ++k) {
    out[k].offset = c.offset;
    out[k].format = c.format;
    out[k].sensor_origins = {c.sensor_origins[k]};
    out[k].source_path = path;
    names->push_back(path + "#" + std::to_string(k));
  }
  for (size_t i = 0; i < c.size(); ++i) {
    const int32_t k = c.origin_index[i];
    if (k >= 0 && static_cast<size_t>(k) < out.size()) out[k].points.push_back(c.points[i]);
  }
  return out;
}

void WriteJson(const std::string& path, const nlohmann::json& j) {
  WriteFileAtomically(path, "register", [&](std::ostream& os) { os << j.dump(1) << "\n"; });
}

// Reads a cloud or, for .png/.pgm/.tif, a depth image with the intrinsics.
class Loader {
 public:
  Loader(const ReadOptions& read, const DepthIntrinsics& intr) : read_(read), intr_(intr) {}
  PointCloud operator()(const std::string& path) const {
    return IsDepthImage(path) ? DepthToCloud(ReadDepthImage(path), intr_)
                              : ReadPointCloud(path, read_);
  }

 private:
  const ReadOptions& read_;
  const DepthIntrinsics& intr_;
};

// --depth-to-cloud: one depth image -> OUT.ply.
void WriteDepthCloud(const std::string& depth_path, const DepthIntrinsics& intr,
                     const std::string& out) {
  PointCloud c = DepthToCloud(ReadDepthImage(depth_path), intr);
  c.source_path = depth_path;
  WritePointCloudPly(out, c);
  if (GetLogLevel() != LogLevel::kQuiet) std::cout << c.size() << " points -> " << out << "\n";
}

// --sweep: composes the listed captures into OUTDIR/merged.ply + transforms.json.
void WriteSweep(const std::string& sweep_path, const SweepOptions& sweep, const Loader& load,
                const std::string& out) {
  std::vector<SweepCapture> caps;
  nlohmann::json tr = {{"inputs", nlohmann::json::array()},
                       {"transforms", nlohmann::json::array()}};
  for (const SweepEntry& e : ReadSweepList(sweep_path)) {
    SweepCapture c{e.file, e.tilt_deg, e.pan_deg, load(e.file)};
    tr["inputs"].push_back(e.file);
    tr["transforms"].push_back(RowMajor(SweepPose(e.tilt_deg, e.pan_deg, sweep.tilt_axis_m)));
    caps.push_back(std::move(c));
  }
  const PointCloud merged = ComposeSweep(caps, sweep);
  tr["frame"] = "0/0 capture, optical (x right, y down, z forward)";
  tr["options"] = OptionsToJson(sweep);
  AtomicFileGroup outputs;  // both files or neither, even when interrupted
  WriteJson(out + "/transforms.json", tr);
  WritePointCloudPly(out + "/merged.ply", merged);
  outputs.Commit();
  if (GetLogLevel() != LogLevel::kQuiet)
    std::cout << caps.size() << " captures, " << merged.size() << " points -> " << out << "\n";
}

// The stations to register: the inputs, or the scans of one multi-scan input
// (then *inputs becomes their names).
std::vector<PointCloud> LoadStations(const Loader& load, std::vector<std::string>* inputs) {
  std::vector<PointCloud> clouds;
  if (inputs->size() == 1) {
    PointCloud c = load((*inputs)[0]);
    if (c.scans.size() < 2 || c.origin_index.size() != c.size())
      throw Error("register", (*inputs)[0],
                  "one input must be a multi-scan file (E57, PTX); give at least two inputs "
                  "(or --sweep, --depth-to-cloud)");
    clouds = SplitStations(c, inputs);
  } else if (inputs->size() < 2) {
    throw Error("register", "", "give at least two inputs (or --sweep, --depth-to-cloud)");
  } else {
    for (const std::string& p : *inputs) {
      clouds.push_back(load(p));
      clouds.back().source_path = p;
    }
  }
  for (size_t i = 0; i < clouds.size(); ++i)
    if (clouds[i].empty()) throw Error("register", (*inputs)[i], "the cloud is empty");
  return clouds;
}

// Writes registration.json, then (every pair registered) transforms.json and
// merged.ply; throws after writing registration.json when a pair failed.
void WriteRegistration(const std::vector<const PointCloud*>& clouds,
                       const std::vector<std::string>& inputs, const RegistrationResult& r,
                       const RegistrationOptions& reg, double seconds, const std::string& out) {
  nlohmann::json rj = RegistrationToJson(r);
  rj["inputs"] = inputs;
  rj["options"] = OptionsToJson(reg);
  rj["time_s"] = seconds;
  nlohmann::json tj = {
      {"inputs", inputs}, {"frame", inputs[0]}, {"transforms", nlohmann::json::array()}};
  for (const auto& T : r.transforms) tj["transforms"].push_back(RowMajor(T));
  rj["transforms"] = tj["transforms"];
  AtomicFileGroup outputs;  // every file or none, even when interrupted
  WriteJson(out + "/registration.json", rj);
  for (const PairResult& p : r.pairs) {
    if (p.ok) continue;
    outputs.Commit();  // the report of the failure is kept
    throw Error("register", inputs[p.source],
                "registration failed: " + p.reason + " (see " + out + "/registration.json)");
  }
  WriteJson(out + "/transforms.json", tj);
  const PointCloud merged = MergeClouds(clouds, r.transforms, reg.merge_voxel_m);
  WritePointCloudPly(out + "/merged.ply", merged);
  outputs.Commit();
  if (GetLogLevel() != LogLevel::kQuiet)
    for (const PairResult& p : r.pairs)
      std::printf("input %d -> %s (%s): RMS %.4f m, overlap %.3f, confidence %.3f\n", p.source,
                  p.target.c_str(), p.method.c_str(), p.rms_m, p.overlap, p.confidence);
}

}  // namespace

int RunRegister(const Args& args) {
  std::vector<std::string> inputs;
  std::string out, pairs_path, sweep_path, depth_path, intrinsics_path;
  RegistrationOptions reg;
  FrameOptions frame;
  ReadOptions read;
  SweepOptions sweep;
  DepthIntrinsics intr;
  po::options_description desc("register options");
  AddCommonFlags(&desc);
  desc.add_options()("input", po::value(&inputs)->multitoken(),
                     "input clouds, the first is the reference")(
      "output,o", po::value(&out), "output directory (OUT.ply for --depth-to-cloud)")(
      "pairs", po::value(&pairs_path), "point correspondences file (coarse alignment)")(
      "sweep", po::value(&sweep_path), "compose a Kinect tilt/pan sweep listed in this file")(
      "depth-to-cloud", po::value(&depth_path), "convert one 16-bit depth image to a cloud")(
      "intrinsics", po::value(&intrinsics_path), "depth intrinsics JSON {fx, fy, cx, cy}");
  RegisterOptions("registration", &reg, &desc);
  RegisterOptions("frame", &frame, &desc);
  RegisterOptions("read", &read, &desc);
  RegisterOptions("sweep", &sweep, &desc);
  RegisterOptions("depth images", &intr, &desc);
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  if (!ParseCommandLine("register", kUsage, args, desc, pos, &vm)) return 0;
  if (out.empty())
    throw Error("register", "", "no output given: use -o (see scan2bim register --help)");
  if (!intrinsics_path.empty()) ReadIntrinsicsJson(intrinsics_path, &intr);
  const Loader load(read, intr);
  if (!depth_path.empty()) {
    WriteDepthCloud(depth_path, intr, out);
    return 0;
  }
  MakeDirectories(out, "register");
  RemoveStaleTemporaries(out);  // a killed earlier run's
  if (!sweep_path.empty()) {
    WriteSweep(sweep_path, sweep, load, out);
    return 0;
  }
  const std::vector<PointCloud> clouds = LoadStations(load, &inputs);
  std::vector<const PointCloud*> ptrs;
  for (const PointCloud& c : clouds) ptrs.push_back(&c);
  const std::vector<PointPair> pairs =
      pairs_path.empty() ? std::vector<PointPair>{} : ReadPointPairs(pairs_path);
  for (const PointPair& p : pairs)
    if (p.from <= 0 || p.from >= static_cast<int>(inputs.size()) || p.to < 0 || p.to >= p.from)
      throw Error("register", pairs_path, "pair indices must satisfy 0 <= TO < FROM < inputs");
  Timer timer;
  const RegistrationResult r = RegisterClouds(ptrs, pairs, reg, frame);
  WriteRegistration(ptrs, inputs, r, reg, timer.Seconds(), out);
  return 0;
}

}  // namespace scan2bim::app
