// Which truth openings the scan observed well enough to be found at all.
// A simulated storey scanned from one station per room leaves many openings
// occluded or sampled at decimetres (1 deg at 10 m is 17 cm); recall over
// every truth opening then measures the scan, not the detector. Both recalls
// are reported: over all truth openings and over the observed ones.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <vector>

#include "scan2bim/eval/measures.h"

namespace scan2bim::eval {

// Density (points per m2) of truth wall/door/window points on the frame
// around each opening: the strips `ring_m` wide beside and above its
// rectangle, within `depth_m` of its wall plane (either face). Openings
// without a wall axis get -1 (unknown: counted as observed).
std::vector<double> OpeningRingDensity(const std::vector<Opening>& openings,
                                       const std::vector<Eigen::Vector3d>& points,
                                       const std::vector<int32_t>& truth_class, double ring_m = 0.5,
                                       double depth_m = 0.4);

// Recall over the openings whose ring density reaches `min_density_per_m2`
// (unknown densities count as observed). Sets s->observed_count,
// s->tp_observed, s->recall_observed and s->unobserved.
void ScoreObserved(const std::vector<double>& density, double min_density_per_m2, OpeningScores* s);

// Per truth wall, which `bin_m` long pieces along it the scan observed: the
// truth wall points within `depth_m` of the face line, between its bottom and
// top, reach `min_density_per_m2` over the piece's face area. A wall beyond a
// depth camera's 4.5 m range, or behind furniture, is not there to be found.
std::vector<std::vector<char>> ObservedWallBins(const std::vector<Wall>& walls,
                                                const std::vector<Eigen::Vector3d>& points,
                                                const std::vector<int32_t>& truth_class,
                                                double min_density_per_m2, double bin_m = 0.25,
                                                double depth_m = 0.1);

// Per truth room label: the plan area (m2) of the part the scan observed,
// the cell_m cells holding its truth floor or ceiling points, closed over
// gaps up to 2 x close_m (a far slab sampled at decimetres), holes enclosed
// by them filled. A depth-camera
// sweep sees a few metres of a large room: its model can only be that part.
std::map<int32_t, double> ObservedRoomArea(const std::vector<Eigen::Vector3d>& points,
                                           const std::vector<int32_t>& truth_class,
                                           const std::vector<int32_t>& truth_room,
                                           double cell_m = 0.1, double close_m = 0.4);

}  // namespace scan2bim::eval
