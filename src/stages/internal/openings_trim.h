// Closed doors flush with the wall face, found by their trim (architrave or
// lining): two jambs standing proud of the face from the floor to a door's
// height, a door's width apart and joined by a head, the panel between
// them not seen through.
#pragma once

#include <cstdint>
#include <vector>

#include "openings_raster.h"
#include "scan2bim/stages/working_cloud.h"

namespace scan2bim::stages::internal {

struct TrimDoor {
  Opening opening;      // class door, state closed, on the host face
  int64_t support = 0;  // trim cells of its jambs
};

// Doors of wall w from its trims, in the raster frame r (built by BuildRaster).
// near_face: points near the face besides w's inliers and band that may be
// trim (a depth camera's noisy trim strips grow into planes of their own, too
// narrow for walls); no other wall's points (a wall ending beside a jamb
// stands proud of the face from floor to ceiling).
std::vector<TrimDoor> TrimDoors(const WorkingCloud& cloud, const Plane& w, const WallRaster& r,
                                const std::vector<int32_t>& near_face, const OpeningOptions& o);

}  // namespace scan2bim::stages::internal
