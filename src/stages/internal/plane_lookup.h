// Planes are referred to by id (openings' host_plane, walls' planes).
#pragma once

#include <vector>

#include "scan2bim/core/building_model.h"

namespace scan2bim::stages::internal {

// The plane with this id (the last one, as the lookups it replaced), or null.
inline const Plane* PlaneWithId(const std::vector<Plane>& planes, int id) {
  const Plane* found = nullptr;
  for (const Plane& p : planes)
    if (p.id == id) found = &p;
  return found;
}

}  // namespace scan2bim::stages::internal
