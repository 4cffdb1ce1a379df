// Internal: small 2D polygon helpers of the simulator (plain Eigen).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace scan2bim::sim::internal {

// Signed area (positive for counter-clockwise).
double SignedArea(const std::vector<Eigen::Vector2d>& polygon);
// Even-odd point in polygon test.
bool PointInPolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);
// Empty when the polygon is a valid simple counter-clockwise polygon, else the reason.
std::string PolygonProblem(const std::vector<Eigen::Vector2d>& polygon);
// Ear-clipping triangulation of a simple CCW polygon: vertex index triples (CCW).
std::vector<std::array<int, 3>> TriangulatePolygon(const std::vector<Eigen::Vector2d>& polygon);
// Distance from p to segment ab and the parameter of the closest point (0..1).
double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b, double* t = nullptr);

}  // namespace scan2bim::sim::internal
