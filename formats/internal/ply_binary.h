// Binary PLY element instances: list counts, instance sizes and the scalar
// properties of one instance (ply_reader.cc walks the data with them).
#pragma once

#include <cstddef>
#include <cstdint>

#include "mapped_file.h"
#include "ply_header.h"

namespace scan2bim::formats::internal {

// An 8..32-bit integer of type t at p (a list count); -1 for other types.
int64_t LoadInteger(const uint8_t* p, ScalarType t, bool swap);

// Size of the binary instance at p, or 0 when it overruns `avail` bytes or a
// list count is negative.
size_t BinaryInstanceSize(const PlyElement& e, const uint8_t* p, size_t avail, bool swap);

// The smallest instance of e: every list empty.
size_t MinInstanceBytes(const PlyElement& e);

// Size of the binary instance i of e at p; throws when it overruns `avail`.
size_t WalkListInstance(const MappedFile& f, const PlyElement& e, const uint8_t* p, size_t avail,
                        bool swap, uint64_t i);

// Copies the scalar properties of the binary instance at p to dst, stepping over each list.
void CopyScalars(const PlyElement& e, const uint8_t* p, bool swap, uint8_t* dst);

}  // namespace scan2bim::formats::internal
