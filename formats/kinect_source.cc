// Depth sources: libfreenect (optional at build time) and fakenect-format recordings.
#include "scan2bim/formats/kinect_source.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "scan2bim/core/atomic_file.h"
#include "scan2bim/core/error.h"
#include "scan2bim/core/options.h"

#ifdef SCAN2BIM_WITH_FREENECT
#include <libfreenect.h>
#endif

namespace scan2bim {
namespace {

constexpr int kWidth = 640, kHeight = 480;
constexpr uint16_t kNoDepth = 2047;  // FREENECT_DEPTH_RAW_NO_VALUE

DepthImage RawToMm(const uint16_t* raw) {
  DepthImage img;
  img.width = kWidth;
  img.height = kHeight;
  img.data.resize(kWidth * kHeight);
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = KinectRawToMm(raw[i]);
  return img;
}

class RecordingSource : public DepthSource {
 public:
  explicit RecordingSource(std::string dir) : dir_(std::move(dir)) {
    std::ifstream in(dir_ + "/INDEX.txt");
    if (!in) throw Error("capture", dir_, "not a recording: no INDEX.txt");
    std::string line;
    while (std::getline(in, line))
      if (line.size() > 2 && line[0] == 'd' && line[1] == '-') files_.push_back(line);
    if (files_.empty()) throw Error("capture", dir_, "the recording has no depth frames");
  }
  std::string Name() const override { return "recording " + dir_; }
  void SetTilt(double) override {}
  DepthImage Grab() override {
    if (next_ >= files_.size())
      throw Error("capture", dir_,
                  "the recording ended after " + std::to_string(files_.size()) + " depth frames");
    const std::string path = dir_ + "/" + files_[next_++];
    std::ifstream in(path, std::ios::binary);
    std::string magic;
    int w = 0, h = 0, maxval = 0;
    in >> magic >> w >> h >> maxval;
    in.get();
    if (magic != "P5" || w != kWidth || h != kHeight)
      throw Error("capture", path, "not a 640x480 fakenect depth frame");
    std::vector<uint16_t> raw(kWidth * kHeight);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size() * 2));
    if (static_cast<size_t>(in.gcount()) != raw.size() * 2)
      throw Error("capture", path, "truncated depth frame");
    return RawToMm(raw.data());
  }

 private:
  std::string dir_;
  std::vector<std::string> files_;
  size_t next_ = 0;
};

#ifdef SCAN2BIM_WITH_FREENECT
class FreenectSource : public DepthSource {
 public:
  FreenectSource(int index, double timeout_s) : timeout_s_(timeout_s) {
    if (freenect_init(&ctx_, nullptr) < 0)
      throw Error("capture", "", "libfreenect failed to start");
    freenect_set_log_level(ctx_, FREENECT_LOG_FATAL);
    freenect_select_subdevices(
        ctx_, static_cast<freenect_device_flags>(FREENECT_DEVICE_MOTOR | FREENECT_DEVICE_CAMERA));
    const int n = freenect_num_devices(ctx_);
    if (n <= 0) {
      freenect_shutdown(ctx_);
      throw Error("capture", "", "no Kinect found (libfreenect sees no device)");
    }
    if (index >= n || freenect_open_device(ctx_, &dev_, index) < 0) {
      freenect_shutdown(ctx_);
      throw Error("capture", "",
                  "cannot open Kinect " + std::to_string(index) + " of " + std::to_string(n) +
                      " (permissions? see the udev rules)");
    }
    freenect_set_user(dev_, this);
    freenect_set_depth_callback(dev_, &FreenectSource::OnDepth);
    if (freenect_set_depth_mode(
            dev_, freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_11BIT)) < 0 ||
        freenect_start_depth(dev_) < 0) {
      Close();
      throw Error("capture", "", "cannot start the Kinect depth stream");
    }
  }
  ~FreenectSource() override { Close(); }
  std::string Name() const override { return "kinect"; }

  void SetTilt(double deg) override {
    if (freenect_set_tilt_degs(dev_, deg) < 0) throw Error("capture", "", "tilt command failed");
    // The motor reports "stopped" until it starts: give it a moment first.
    const auto start = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    while (Elapsed(start) < timeout_s_) {
      freenect_update_tilt_state(dev_);
      if (freenect_get_tilt_status(freenect_get_tilt_state(dev_)) != TILT_STATUS_MOVING) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    throw Error("capture", "", "the tilt motor did not stop within the timeout");
  }

  DepthImage Grab() override {
    have_ = false;
    const auto start = std::chrono::steady_clock::now();
    while (!have_) {
      if (freenect_process_events(ctx_) < 0) throw Error("capture", "", "libfreenect event error");
      if (Elapsed(start) > timeout_s_)
        throw Error("capture", "", "no depth frame within the timeout");
    }
    return RawToMm(frame_.data());
  }

 private:
  static void OnDepth(freenect_device* dev, void* data, uint32_t) {
    auto* self = static_cast<FreenectSource*>(freenect_get_user(dev));
    const auto* raw = static_cast<const uint16_t*>(data);
    self->frame_.assign(raw, raw + kWidth * kHeight);
    self->have_ = true;
  }
  static double Elapsed(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  }
  void Close() {
    if (dev_) {
      freenect_stop_depth(dev_);
      freenect_close_device(dev_);
      dev_ = nullptr;
    }
    if (ctx_) freenect_shutdown(ctx_);
    ctx_ = nullptr;
  }

  freenect_context* ctx_ = nullptr;
  freenect_device* dev_ = nullptr;
  double timeout_s_;
  std::vector<uint16_t> frame_;
  bool have_ = false;
};
#endif

}  // namespace

void CaptureOptions::Check() const {
  CheckOptionRanges("capture", *this);
  if (tilt_max_deg < tilt_min_deg)
    throw Error("capture", "", "capture_tilt_max_deg must be >= capture_tilt_min_deg");
}

uint16_t KinectRawToMm(uint16_t raw) {
  if (raw >= kNoDepth) return 0;
  const double inv = raw * -0.0030711016 + 3.3309495161;  // libfreenect's disparity fit, 1/m
  if (inv <= 0) return 0;
  return static_cast<uint16_t>(std::min(65535.0, std::round(1000.0 / inv)));
}

uint16_t KinectMmToRaw(uint16_t mm) {
  if (mm == 0) return kNoDepth;
  const double raw = (1000.0 / mm - 3.3309495161) / -0.0030711016;
  if (raw < 0 || raw >= kNoDepth) return kNoDepth;
  return static_cast<uint16_t>(std::lround(raw));
}

bool KinectSupported() {
#ifdef SCAN2BIM_WITH_FREENECT
  return true;
#else
  return false;
#endif
}

std::unique_ptr<DepthSource> OpenKinect(int index, double timeout_s) {
#ifdef SCAN2BIM_WITH_FREENECT
  return std::make_unique<FreenectSource>(index, timeout_s);
#else
  (void)index;
  (void)timeout_s;
  throw Error("capture", "",
              "this build has no libfreenect (install libfreenect-dev and rebuild with "
              "-DSCAN2BIM_WITH_FREENECT=ON), so no Kinect can be driven; --recording DIR works");
#endif
}

std::unique_ptr<DepthSource> OpenRecording(const std::string& dir) {
  return std::make_unique<RecordingSource>(dir);
}

void WriteRecording(const std::string& dir, const std::vector<DepthImage>& frames) {
  MakeDirectories(dir, "write");
  std::ostringstream index;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].width != kWidth || frames[i].height != kHeight)
      throw Error("write", dir, "recordings hold 640x480 frames");
    char name[96];
    // Frames 1/30 s apart; fakenect paces playback by these times.
    std::snprintf(name, sizeof name, "d-%.6f-%u-0.pgm", 1.0 + i / 30.0,
                  static_cast<unsigned>(1000 + 33 * i));
    std::vector<uint16_t> raw(frames[i].data.size());
    for (size_t p = 0; p < raw.size(); ++p) raw[p] = KinectMmToRaw(frames[i].data[p]);
    WriteFileAtomically(dir + "/" + name, "write", [&](std::ostream& os) {
      os << "P5 " << kWidth << " " << kHeight << " 65535\n";
      os.write(reinterpret_cast<const char*>(raw.data()),
               static_cast<std::streamsize>(raw.size() * 2));
    });
    index << name << "\n";
  }
  WriteFileAtomically(dir + "/INDEX.txt", "write", [&](std::ostream& os) { os << index.str(); });
}

}  // namespace scan2bim
