// PTX (Leica Cyclone) reader: one or more scans, each a header (columns, rows,
// scanner position, scanner axes, 4x4 transform with the translation in its
// last row) and columns*rows lines "x y z intensity [r g b]" in scanner
// coordinates, "0 0 0" meaning no return. Streams the file in blocks.
#include <Eigen/Core>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>
#include <utility>

#include "internal/columns.h"
#include "internal/input_file.h"
#include "internal/readers.h"
#include "internal/text_scan.h"
#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

// Bytes read per block; a line longer than this is not PTX.
constexpr size_t kBlockBytes = size_t(4) << 20;
// The header's scanner position and the 4x4's translation should agree (both
// are the registered scanner position); a larger gap is reported.
constexpr double kPositionMismatchM = 1e-3;

class LineReader {
 public:
  explicit LineReader(const InputFile& f) : f_(f), buf_(kBlockBytes) {}

  // The next line without its end-of-line; false at the end of the file.
  bool Next(std::string_view* line) {
    for (;;) {
      const char* b = buf_.data() + pos_;
      const char* nl = static_cast<const char*>(std::memchr(b, '\n', end_ - pos_));
      if (nl || (eof_ && pos_ < end_)) {
        const size_t n = nl ? size_t(nl - b) : end_ - pos_;
        *line = std::string_view(b, n);
        if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
        pos_ += n + (nl ? 1 : 0);
        ++line_;
        return true;
      }
      if (eof_) return false;
      Fill();
    }
  }
  size_t line_number() const { return line_; }
  uint64_t consumed() const { return offset_ - (end_ - pos_); }  // bytes of the lines returned

 private:
  void Fill() {
    std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
    end_ -= pos_;
    pos_ = 0;
    if (end_ == buf_.size()) {
      throw Error("read", f_.path(),
                  "PTX line " + std::to_string(line_ + 1) + " is longer than 4 MiB");
    }
    const size_t got =
        f_.ReadAt(offset_, buf_.size() - end_, reinterpret_cast<uint8_t*>(buf_.data() + end_));
    offset_ += got;
    end_ += got;
    eof_ = offset_ >= f_.size() || got == 0;
  }

  const InputFile& f_;
  std::vector<char> buf_;
  size_t pos_ = 0, end_ = 0, line_ = 0;
  uint64_t offset_ = 0;
  bool eof_ = false;
};

// Parses the numbers of one line into out; returns their count (max_n + 1 if more).
size_t Numbers(std::string_view line, double* out, size_t max_n, bool* bad) {
  const char* p = line.data();
  const char* e = p + line.size();
  size_t n = 0;
  *bad = false;
  while ((p = SkipSeparators(p, e)) < e) {
    double v;
    const char* q = ParseNumber(p, e, &v);
    if (!q) {
      *bad = true;
      return n;
    }
    if (n == max_n) return max_n + 1;
    out[n++] = v;
    p = q;
  }
  return n;
}

class PtxParser {
 public:
  explicit PtxParser(const std::string& path) : file_(path), lines_(file_) {}

  PointCloud Run() {
    cloud_.format = "ptx";
    cloud_.fields = {"x", "y", "z", "intensity"};
    std::string_view line;
    while (NextNonEmpty(&line)) Scan(line);
    if (cloud_.scans.empty()) Fail(lines_.line_number(), "no PTX scan header");
    for (size_t k = 0; k < origins_.size(); ++k) {
      const Eigen::Vector3d o = origins_[k] - cloud_.offset;
      cloud_.sensor_origins.emplace_back(ToFloat(o.x()), ToFloat(o.y()), ToFloat(o.z()));
    }
    if (no_return_ > 0) {
      cloud_.warnings.push_back("dropped " + std::to_string(no_return_) +
                                " points without return (0 0 0)");
    }
    if (cloud_.colors.size() != cloud_.size() && !cloud_.colors.empty())
      cloud_.colors.resize(cloud_.size(), {0, 0, 0});
    FinishCloud(file_.path(), &cloud_);
    return std::move(cloud_);  // a member: no implicit move
  }

 private:
  [[noreturn]] void Fail(size_t line, const std::string& cause) const {
    throw Error("read", file_.path(), "PTX line " + std::to_string(line) + ": " + cause);
  }

  bool NextNonEmpty(std::string_view* line) {
    while (lines_.Next(line)) {
      if (SkipSeparators(line->data(), line->data() + line->size()) != line->data() + line->size())
        return true;
    }
    return false;
  }

  // One header line of exactly n numbers.
  void HeaderLine(size_t n, double* out, const char* what) {
    std::string_view line;
    if (!lines_.Next(&line))
      Fail(lines_.line_number() + 1, std::string("file ends before the ") + what);
    bool bad = false;
    if (Numbers(line, out, n, &bad) != n || bad) {
      Fail(lines_.line_number(), std::string("expected ") + std::to_string(n) + " numbers (the " +
                                     what + "), found '" + std::string(line.substr(0, 60)) + "'");
    }
  }

  uint64_t Count(std::string_view line, const char* what) {
    const char* p = SkipSeparators(line.data(), line.data() + line.size());
    const char* e = TokenEnd(p, line.data() + line.size());
    uint64_t v = 0;
    if (!IsUnsignedInteger(p, e) ||
        SkipSeparators(e, line.data() + line.size()) != line.data() + line.size()) {
      Fail(lines_.line_number(), std::string("expected the ") + what + " of scan " +
                                     std::to_string(cloud_.scans.size()) + ", found '" +
                                     std::string(line.substr(0, 60)) + "'");
    }
    std::from_chars(p, e, v);
    return v;
  }

  void Scan(std::string_view first) {
    const size_t index = cloud_.scans.size();
    const uint64_t cols = Count(first, "column count");
    std::string_view line;
    if (!lines_.Next(&line)) Fail(lines_.line_number() + 1, "file ends before the row count");
    const uint64_t rows = Count(line, "row count");
    double pos[3], axes[9], m[16];
    HeaderLine(3, pos, "scanner position");
    for (int a = 0; a < 3; ++a) HeaderLine(3, axes + 3 * a, "scanner axis");
    for (int r = 0; r < 4; ++r) HeaderLine(4, m + 4 * r, "4x4 transform row");
    // Every point line has at least "0 0 0 0" and a newline: 8 bytes. Exact,
    // without overflow: one huge column count with one row must fail here,
    // not in Reserve() (the fuzzer's std::bad_alloc).
    const uint64_t most_points = file_.size() / 8;
    if (cols != 0 && (cols > most_points || rows > most_points / cols)) {
      Fail(lines_.line_number(), "header says " + std::to_string(cols) + " x " +
                                     std::to_string(rows) + " points, more than the file holds");
    }
    // Row-vector convention: p' = p * M, so the column-vector rotation is M's
    // upper 3x3 transposed and the translation is its last row.
    Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) pose(c, r) = m[4 * r + c];
    for (int c = 0; c < 3; ++c) pose(c, 3) = m[12 + c];
    if (!pose.allFinite()) Fail(lines_.line_number(), "non-finite 4x4 transform");
    const Eigen::Vector3d origin = pose.topRightCorner<3, 1>();
    if ((origin - Eigen::Vector3d(pos[0], pos[1], pos[2])).norm() > kPositionMismatchM) {
      cloud_.warnings.push_back("PTX scan " + std::to_string(index) +
                                ": header scanner position differs from the 4x4 translation; "
                                "the translation (where the points' origin goes) is used");
    }
    const size_t before = cloud_.size();
    const uint64_t start = lines_.consumed();
    Reserve(cols * rows);
    Points(cols * rows, pose, index);
    if (index == 0 && cols * rows > 0)
      bytes_per_line_ = double(lines_.consumed() - start) / double(cols * rows);
    ScanInfo info;
    info.name = "scan " + std::to_string(index) + " (" + std::to_string(cols) + " x " +
                std::to_string(rows) + ")";
    info.points = cloud_.size() - before;
    info.records = size_t(cols * rows);
    info.pose = pose;
    info.fields = colored_scan_
                      ? std::vector<std::string>{"x", "y", "z", "intensity", "red", "green", "blue"}
                      : std::vector<std::string>{"x", "y", "z", "intensity"};
    cloud_.scans.push_back(info);
    origins_.push_back(origin);
  }

  void Points(uint64_t count, const Eigen::Matrix4d& pose, size_t index) {
    const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = pose.topRightCorner<3, 1>();
    auto& station = cloud_.int_fields["station"];
    size_t columns = 0;
    colored_scan_ = false;
    for (uint64_t i = 0; i < count; ++i) {
      std::string_view line;
      if (!lines_.Next(&line)) {
        Fail(lines_.line_number() + 1, "truncated PTX: scan " + std::to_string(index) +
                                           " header says " + std::to_string(count) +
                                           " points, the file ends after " + std::to_string(i));
      }
      double v[7];
      bool bad = false;
      const size_t n = Numbers(line, v, 7, &bad);
      if (bad || (n != 4 && n != 7) || (columns != 0 && n != columns)) {
        Fail(lines_.line_number(), "expected a point 'x y z intensity [r g b]' (point " +
                                       std::to_string(i) + " of scan " + std::to_string(index) +
                                       "), found '" + std::string(line.substr(0, 60)) + "'");
      }
      if (columns == 0) StartColumns(columns = n);
      if (v[0] == 0 && v[1] == 0 && v[2] == 0) {
        ++no_return_;
        continue;
      }
      const Eigen::Vector3d p = r * Eigen::Vector3d(v[0], v[1], v[2]) + t;
      if (!p.allFinite()) {
        ++cloud_.dropped_nonfinite;
        continue;
      }
      if (cloud_.points.empty()) cloud_.offset = ChooseOffset(p, p);
      const Eigen::Vector3d q = p - cloud_.offset;
      cloud_.points.emplace_back(ToFloat(q.x()), ToFloat(q.y()), ToFloat(q.z()));
      cloud_.intensity.push_back(ToFloat(v[3]));
      cloud_.origin_index.push_back(int32_t(index));
      station.push_back(int32_t(index));
      if (n == 7) {
        std::array<uint8_t, 3> rgb;
        for (int c = 0; c < 3; ++c) rgb[c] = uint8_t(std::clamp(std::lround(v[4 + c]), 0L, 255L));
        cloud_.colors.push_back(rgb);
      } else if (!cloud_.colors.empty()) {
        cloud_.colors.push_back({0, 0, 0});
      }
    }
  }

  // Capacity for this scan, or for the whole rest of the file as the first
  // scan's bytes per line predict it: one reallocation per file, not doubling.
  void Reserve(uint64_t count) {
    uint64_t want = cloud_.size() + count;
    if (bytes_per_line_ > 0)
      want = std::max<uint64_t>(
          want, cloud_.size() +
                    uint64_t(double(file_.size() - lines_.consumed()) / bytes_per_line_ * 1.02));
    if (cloud_.points.capacity() >= want) return;
    cloud_.points.reserve(want);
    cloud_.intensity.reserve(want);
    cloud_.origin_index.reserve(want);
    cloud_.int_fields["station"].reserve(want);
  }

  // A scan with colour after scans without: earlier points get black.
  void StartColumns(size_t n) {
    colored_scan_ = n == 7;
    if (colored_scan_ && cloud_.colors.size() != cloud_.size())
      cloud_.colors.resize(cloud_.size(), {0, 0, 0});
    if (colored_scan_ && cloud_.fields.size() == 4)
      cloud_.fields.insert(cloud_.fields.end(), {"red", "green", "blue"});
  }

  InputFile file_;
  LineReader lines_;
  PointCloud cloud_;
  std::vector<Eigen::Vector3d> origins_;
  size_t no_return_ = 0;
  double bytes_per_line_ = 0;  // of the first scan
  bool colored_scan_ = false;
};

}  // namespace

PointCloud ReadPtx(const std::string& path) { return PtxParser(path).Run(); }

}  // namespace scan2bim::formats::internal
