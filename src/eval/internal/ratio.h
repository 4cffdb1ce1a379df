// A share that has no value when its denominator is empty (reported as null,
// not as 0 or NaN).
#pragma once

#include <optional>

namespace scan2bim::eval::internal {

inline std::optional<double> Ratio(double num, double den) {
  if (den <= 0) return std::nullopt;
  return num / den;
}

}  // namespace scan2bim::eval::internal
