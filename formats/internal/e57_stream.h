// The binary layer of E57: a compressed-vector section read packet by packet,
// its bytestreams bit-unpacked into batches of records (one column of doubles
// per prototype field). Only one packet and the bytestreams' unconsumed tails
// are held, whatever the record count.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "e57_pages.h"
#include "e57_xml.h"

namespace scan2bim::formats::internal {

// Batches of records: columns[f][i] is field f of record i, i < n.
using E57Batch = std::function<void(size_t n, const std::vector<std::vector<double>>& columns)>;

// Decodes the scan's record_count records; throws Error("read", path, ...) on
// a bad section header, a packet or bytestream overrunning its bounds, or
// fewer records than promised.
void DecodeE57Scan(E57Pages* pages, const E57Scan& scan, size_t index, const E57Batch& batch);

}  // namespace scan2bim::formats::internal
