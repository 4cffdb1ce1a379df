#include "scan2bim/core/point_cloud.h"

namespace scan2bim {
namespace {
const char* const kNames[kNumPointClasses] = {"other", "floor", "ceiling",
                                              "wall",  "door",  "window"};
}

const char* PointClassName(PointClass c) {
  int i = static_cast<int>(c);
  return (i >= 0 && i < kNumPointClasses) ? kNames[i] : "unknown";
}

bool ParsePointClass(const std::string& name, PointClass* out) {
  for (int i = 0; i < kNumPointClasses; ++i) {
    if (name == kNames[i]) {
      *out = static_cast<PointClass>(i);
      return true;
    }
  }
  return false;
}

}  // namespace scan2bim
