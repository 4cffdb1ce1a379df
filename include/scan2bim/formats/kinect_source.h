// Depth frame sources for `capture`: a Kinect v1 through libfreenect (or its
// fake device), and recorded frames with the same interface.
#pragma once

#include <memory>
#include <string>

#include "scan2bim/core/option_range.h"
#include "scan2bim/formats/depth_image.h"

namespace scan2bim {

class DepthSource {
 public:
  virtual ~DepthSource() = default;
  virtual std::string Name() const = 0;
  // Moves the tilt motor and waits until it stops (recordings: no-op).
  virtual void SetTilt(double tilt_deg) = 0;
  // The next depth frame in millimetres; throws Error("capture", ...) on failure.
  virtual DepthImage Grab() = 0;
};

// The tilt sweep of `capture` (paper 000 §2: every 10° in [-30°, 30°]).
struct CaptureOptions {
  double tilt_min_deg = -30, tilt_max_deg = 30, tilt_step_deg = 10;
  int skip_frames = 2;
  int device = 0;
  double timeout_s = 10;
  template <class V>
  void Visit(V& v) {
    v("capture_tilt_min_deg", tilt_min_deg, Ge(-31), "first tilt of the sweep (degrees)");
    v("capture_tilt_max_deg", tilt_max_deg, Le(31), "last tilt of the sweep (degrees)");
    v("capture_tilt_step_deg", tilt_step_deg, Gt(0), "tilt step (degrees)");
    v("capture_skip_frames", skip_frames, Ge(0),
      "depth frames dropped after each tilt move (auto exposure, motion)");
    v("capture_device", device, Ge(0), "Kinect device index");
    v("capture_timeout_s", timeout_s, Gt(0), "timeout per tilt move and per frame (seconds)");
  }
  void Check() const;
};

// True when this build has libfreenect.
bool KinectSupported();

// Opens Kinect number `index`. Throws Error("capture", "", ...) with "no
// Kinect found" when none is attached, or when the build has no libfreenect.
std::unique_ptr<DepthSource> OpenKinect(int index, double timeout_s);

// A fakenect recording (INDEX.txt naming d-<time>-<timestamp>-*.pgm files of
// raw 11-bit disparity, native byte order), played in order.
std::unique_ptr<DepthSource> OpenRecording(const std::string& dir);
// Writes such a recording from millimetre frames (tests, replays).
void WriteRecording(const std::string& dir, const std::vector<DepthImage>& frames_mm);

// libfreenect's 11-bit disparity <-> depth (mm, 0 = none).
uint16_t KinectRawToMm(uint16_t raw);
uint16_t KinectMmToRaw(uint16_t mm);

}  // namespace scan2bim
