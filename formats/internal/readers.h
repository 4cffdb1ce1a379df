// The per-format readers behind ReadPointCloud. Each throws
// Error("read", path, cause) and returns a cloud finished by FinishCloud.
#pragma once

#include <memory>

#include "chunk_reader.h"
#include "mapped_file.h"
#include "scan2bim/core/point_cloud.h"
#include "scan2bim/formats/read_cloud.h"

namespace scan2bim::formats::internal {

PointCloud ReadPly(const MappedFile& file);
PointCloud ReadPcd(const MappedFile& file);
// Text: XYZ, PTS, TXT, CSV, ASC. `format` is recorded in PointCloud::format.
PointCloud ReadText(const MappedFile& file, const std::string& format);
PointCloud ReadLas(const MappedFile& file);
// The same parsers read in chunks (the file must outlive the reader).
std::unique_ptr<ChunkReader> OpenPlyChunks(const MappedFile& file);
std::unique_ptr<ChunkReader> OpenTextChunks(const MappedFile& file, const std::string& format);
std::unique_ptr<ChunkReader> OpenLasChunks(const MappedFile& file);
// The streaming readers open the file themselves (no whole-file mapping).
// E57: every data3D scan posed into the file frame, one sensor origin per scan.
PointCloud ReadE57(const std::string& path);
// PTX: every scan transformed by its 4x4, one sensor origin per scan.
PointCloud ReadPtx(const std::string& path);

// The format ReadPointCloud reads `path` as when the streaming readers (E57,
// PTX) take it, else ""; sets *ext to the lower-case extension.
std::string UnmappedFormat(const std::string& path, const ReadOptions& options, std::string* ext);
// The format of a mapped file: forced, by extension, or sniffed (a warning
// when the content contradicts the extension).
std::string MappedFormat(const MappedFile& file, const std::string& ext, const ReadOptions& options,
                         std::string* warning);

}  // namespace scan2bim::formats::internal
