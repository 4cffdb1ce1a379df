// ReadPointCloud: picks the reader by the forced format, the extension, then
// the content (magic bytes win when they contradict the extension).
#include "scan2bim/formats/read_cloud.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "internal/mapped_file.h"
#include "internal/readers.h"
#include "scan2bim/core/error.h"

namespace scan2bim {
namespace {

using formats::internal::MappedFile;

const char* const kTextExtensions[] = {"xyz", "pts", "txt", "csv", "asc"};

bool IsText(const std::string& f) {
  return std::find(std::begin(kTextExtensions), std::end(kTextExtensions), f) !=
         std::end(kTextExtensions);
}

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// "ply", "pcd", "las", "xyz" (plausible text) or "" from the first bytes.
std::string SniffFormat(const MappedFile& f) {
  std::string_view v = f.view().substr(0, 4096);
  if (v.substr(0, 4) == "LASF") return "las";
  if (v.size() >= 4 && v.substr(0, 3) == "ply" && (v[3] == '\n' || v[3] == '\r')) return "ply";
  size_t pos = 0;
  while (pos < v.size()) {  // PCD: comments, then VERSION or FIELDS
    size_t nl = v.find('\n', pos);
    std::string_view line = v.substr(pos, nl == std::string_view::npos ? nl : nl - pos);
    if (line.substr(0, 7) == "VERSION" || line.substr(0, 6) == "FIELDS") return "pcd";
    if (line.empty() || line[0] != '#') break;
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
  bool digits = false;
  for (unsigned char c : v) {
    if (c < 32 && c != '\n' && c != '\r' && c != '\t') return "";
    if (c == 127) return "";
    digits |= std::isdigit(c) != 0;
  }
  return digits ? "xyz" : "";
}

// "e57" or "ptx" when the streaming readers take the file, else "".
// The E57 signature wins over any extension; PTX is known by extension only.
std::string StreamedFormat(const std::string& path, const std::string& ext,
                           const std::string& forced) {
  if (forced == "e57" || forced == "ptx") return forced;
  if (forced != "auto") return "";
  char sig[8] = {};
  std::ifstream in(path, std::ios::binary);
  if (in && in.read(sig, 8) && std::memcmp(sig, "ASTM-E57", 8) == 0) return "e57";
  return ext == "e57" || ext == "ptx" ? ext : "";
}

PointCloud Dispatch(const MappedFile& f, const std::string& format) {
  if (format == "ply") return formats::internal::ReadPly(f);
  if (format == "pcd") return formats::internal::ReadPcd(f);
  if (format == "las") return formats::internal::ReadLas(f);
  return formats::internal::ReadText(f, format);
}

}  // namespace

void ReadOptions::Check() const {
  if (format == "auto" || format == "ply" || format == "pcd" || format == "las" ||
      format == "e57" || format == "ptx" || IsText(format)) {
    return;
  }
  throw Error("options", "",
              "unknown input_format '" + format +
                  "' (expected auto, ply, pcd, xyz, pts, txt, las, e57, ptx)");
}

std::vector<std::string> SupportedInputExtensions() {
  std::vector<std::string> out = {"ply", "pcd", "las", "e57", "ptx"};
  out.insert(out.end(), std::begin(kTextExtensions), std::end(kTextExtensions));
  return out;
}

}  // namespace scan2bim

namespace scan2bim::formats::internal {

std::string MappedFormat(const MappedFile& file, const std::string& ext, const ReadOptions& options,
                         std::string* warning) {
  if (options.format != "auto") return options.format;
  if (ext == "laz") {
    throw Error("read", file.path(), "LAZ compression is not supported; decompress with laszip");
  }
  const std::string sniffed = SniffFormat(file);
  const bool known_ext = ext == "ply" || ext == "pcd" || ext == "las" || IsText(ext);
  if (known_ext) {
    const std::string by_ext = IsText(ext) ? "xyz" : ext;
    if (sniffed.empty() || sniffed == by_ext) return ext;
    *warning = "extension ." + ext + " but the content is " + sniffed + "; read as " + sniffed;
    return sniffed;
  }
  if (sniffed.empty()) {
    throw Error(
        "read", file.path(),
        "unknown format: extension '" + ext +
            "' is not one of ply, pcd, las, e57, ptx, xyz, pts, txt, csv, asc and the content is "
            "not recognisable");
  }
  return sniffed;
}

std::string UnmappedFormat(const std::string& path, const ReadOptions& options, std::string* ext) {
  *ext = LowerExtension(path);
  return StreamedFormat(path, *ext, options.format);
}

}  // namespace scan2bim::formats::internal

namespace scan2bim {

PointCloud ReadPointCloud(const std::string& path, const ReadOptions& options) {
  options.Check();
  std::string ext;
  const std::string streamed = formats::internal::UnmappedFormat(path, options, &ext);
  if (streamed == "e57") {
    PointCloud cloud = formats::internal::ReadE57(path);
    if (ext != "e57" && options.format == "auto")
      cloud.warnings.push_back("extension ." + ext + " but the content is e57; read as e57");
    return cloud;
  }
  if (streamed == "ptx") return formats::internal::ReadPtx(path);
  MappedFile file(path);  // throws for missing files, directories, empty files
  std::string warning;
  const std::string format = formats::internal::MappedFormat(file, ext, options, &warning);
  PointCloud cloud;
  try {
    cloud = Dispatch(file, format);
  } catch (const Error& as_text) {
    // Text in a .ply/.pcd/.las file that is no text cloud either: most likely
    // a broken header, so the extension's reader says what is wrong first.
    if (warning.empty() || format != "xyz") throw;
    std::string cause;
    try {
      Dispatch(file, ext);
    } catch (const Error& e) {
      cause = e.cause();
    }
    if (cause.empty()) throw;
    throw Error("read", path, cause + " (read as text instead: " + as_text.cause() + ")");
  }
  if (!warning.empty()) cloud.warnings.push_back(warning);
  return cloud;
}

}  // namespace scan2bim
