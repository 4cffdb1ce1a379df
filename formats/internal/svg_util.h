// Small SVG helpers shared by the plan writer and the HTML report (internal).
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <string>

#include "scan2bim/core/frame.h"
#include "scan2bim/core/math.h"

namespace scan2bim::formats::internal {

// Shortest decimal with millimetre precision ("1.25", "-3", "0.005").
std::string Num(double v);
// "x,y" of a plan point in SVG coordinates (y flipped).
std::string SvgPoint(const Eigen::Vector2d& p);

struct Bounds {
  Eigen::Vector2d lo{kInf, kInf}, hi{-kInf, -kInf};
  void Add(const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool empty() const { return lo.x() > hi.x(); }
  void Grow(double m) {
    lo.array() -= m;
    hi.array() += m;
  }
};

// XML prolog and <svg> for the plan rectangle [x0, x1] x [y0, y1] (metres),
// printed at 1:50.
void SvgHeader(double x0, double y0, double x1, double y1, std::ostream& os);
// A scale bar of 1, 2, 5, 10, ... m (at most a third of `width_m`) from `at`.
void ScaleBar(const Eigen::Vector2d& at, double width_m, std::ostream& os);
// The input frame's axes as seen in the plan (those not along the up axis).
void FrameAxes(const Eigen::Vector2d& at, const Frame& frame, std::ostream& os);

}  // namespace scan2bim::formats::internal
