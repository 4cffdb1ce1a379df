// Which truth openings the scan observed well enough to be found at all.
// A simulated storey scanned from one station per room leaves many openings
// occluded or sampled at decimetres (1 deg at 10 m is 17 cm); recall over
// every truth opening then measures the scan, not the detector. Both recalls
// are reported: over all truth openings and over the observed ones. Doors and
// windows: observed_openings.cc; walls and rooms: observed.cc.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <vector>

#include "scan2bim/core/point_cloud.h"
#include "scan2bim/eval/measures.h"

namespace scan2bim::eval {

// Whether the scan observed each truth door or window well enough to find
// it. A detector finds an opening as a hole in its wall bounded by seen wall
// (or by its own frame, reveals or leaf), so each side of the surround is
// looked at on its own: the strips `strip_m` beside (the jambs), above (the
// head) and below (the sill) it, each reaching `band_m` into the opening,
// with only the opening's host wall faces' points (both faces of the wall,
// from the truth's "cuts") and the opening's own points counting, not other
// walls in front or behind. A side is seen when min_side_cover of its
// `bin_m` bins hold min_density_per_m2; it is absent (nothing to see) when
// the host face ends there (a corner, floor, ceiling) or a neighbouring
// opening on the same wall takes its place (a ribbon's shared jamb bar).
// Observed: both jambs seen; or a jamb with the other absent and the head or
// sill seen; or a jamb with both head and sill seen. One dense side is not
// enough: a Kinect sweep stops at its ~4.5 m range in the middle of a far
// window, seeing the near jamb but neither the far one nor the wall below.
struct OpeningObservedOptions {
  double strip_m = 0.5;             // width of each side strip out of the opening
  double band_m = 0.1;              // each strip reaches this far into the opening (frame, reveal)
  double depth_m = 0.6;             // points this far from the wall plane (a 0.6 m wall's far face)
  double bin_m = 0.25;              // bin length along each strip
  double min_density_per_m2 = 100;  // points per m2 for a bin to be seen (10 cm spacing)
  double min_side_cover = 0.5;      // share of a strip's bins seen for the side to be seen
  double min_present_share = 0.3;   // a strip cut shorter than this share of strip_m is absent
  // Throws Error("evaluate", "", ...) on a value out of range.
  void Check() const;
};

// Per truth opening: the cover of each side (share of bins seen; -1 absent).
struct OpeningObservation {
  enum Side { kLeft = 0, kRight = 1, kHead = 2, kSill = 3 };
  bool known = false;  // false: no wall axis or size (counted as observed)
  double cover[4] = {-1, -1, -1, -1};
  double min_side_cover = 0.5;
  bool Observed() const;
};

// `walls`: the truth walls (their `element` and extent limit the strips);
// `truth_element`: the truth cloud's element labels (empty: any wall / door /
// window point within depth_m counts, as for a truth without elements).
std::vector<OpeningObservation> ObserveOpenings(const std::vector<Opening>& openings,
                                                const std::vector<Wall>& walls,
                                                const std::vector<Eigen::Vector3d>& points,
                                                const std::vector<int32_t>& truth_class,
                                                const std::vector<int32_t>& truth_element,
                                                const OpeningObservedOptions& options = {});

// Predictions of class `cls` (door or window) without a match that lie on a
// truth opening the truth does not list (one of a room without a station,
// seen through a doorway: its points keep their class but no element): at
// least min_points such truth points inside the prediction's rectangle on
// its wall, within 0.3 m of its plane, and a quarter of the truth points
// there. Like a model wall on an unlisted truth wall they are right: moved
// from s->false_positives to s->on_unlisted, then fp, precision and f1 are
// updated. unlisted_openings.cc.
void ScoreOnUnlisted(const std::vector<Opening>& pred, PointClass cls,
                     const std::vector<Eigen::Vector3d>& points,
                     const std::vector<int32_t>& truth_class,
                     const std::vector<int32_t>& truth_element, int min_points, OpeningScores* s);

// Recall over the openings observed (unknown ones count as observed). Sets
// s->observed_count, s->tp_observed, s->recall_observed and s->unobserved.
void ScoreObserved(const std::vector<OpeningObservation>& observation, OpeningScores* s);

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
