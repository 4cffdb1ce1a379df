// Numeric helpers shared by every module: angle units and order statistics.
// "No value" is a std::optional here, not a 1e300 or NaN sentinel.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace scan2bim {

constexpr double kPi = 3.14159265358979323846;
// Radians per degree: `angle_deg * kDeg`.
constexpr double kDeg = kPi / 180.0;
// No bound (a split part's open side), or the start of a min/max scan: a
// comparison with it needs no special case, unlike a 1e300 stand-in.
constexpr double kInf = std::numeric_limits<double>::infinity();

// deg * pi / 180 in this order: the same double as the `deg * M_PI / 180.0`
// it replaces, which may differ from `deg * kDeg` in the last bit.
constexpr double Radians(double deg) { return deg * kPi / 180.0; }
constexpr double Degrees(double rad) { return rad * 180.0 / kPi; }

// The k-th smallest value (0-based, k < size), partially reordering *v.
template <typename T>
T NthSmallest(std::vector<T>* v, size_t k) {
  std::nth_element(v->begin(), v->begin() + k, v->end());
  return (*v)[k];
}

// The value of rank size/2: for an even size the upper of the two middle
// values, not their mean (no new value is made up). None when empty.
template <typename T>
std::optional<T> Median(std::vector<T> v) {
  if (v.empty()) return std::nullopt;
  return NthSmallest(&v, v.size() / 2);
}

// The value of rank floor(q * (size - 1)), q in [0, 1]. None when empty.
template <typename T>
std::optional<T> Quantile(std::vector<T> v, double q) {
  if (v.empty()) return std::nullopt;
  const double r = std::clamp(q, 0.0, 1.0) * double(v.size() - 1);
  return NthSmallest(&v, size_t(r));
}

}  // namespace scan2bim
