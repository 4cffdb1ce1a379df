// Test-only E57 and PTX writers: enough of ASTM E2807 (pages with CRC-32C, XML
// section, compressed vectors with continuous bit-packed bytestreams split
// over several data packets) and of PTX to round-trip simulated scans.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace scan2bim::testing {

inline uint32_t TestCrc32c(const uint8_t* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ ((c & 1) ? 0x82F63B78u : 0u);
  }
  return c ^ 0xFFFFFFFFu;
}

// One prototype field: its XML element and its raw (unsigned, min-subtracted) values.
struct E57TestField {
  std::string xml;
  int bits = 0;
  std::vector<uint64_t> raw;
};

inline E57TestField FloatField(const std::string& name, const std::vector<double>& v, bool single) {
  E57TestField f;
  f.xml = "<" + name + " type=\"Float\" precision=\"" + (single ? "single" : "double") + "\"/>";
  f.bits = single ? 32 : 64;
  for (double d : v) {
    if (single) {
      float x = float(d);
      uint32_t u;
      std::memcpy(&u, &x, 4);
      f.raw.push_back(u);
    } else {
      uint64_t u;
      std::memcpy(&u, &d, 8);
      f.raw.push_back(u);
    }
  }
  return f;
}

inline int BitsOf(int64_t lo, int64_t hi) {
  const uint64_t range = uint64_t(hi) - uint64_t(lo);
  return range == 0 ? 0 : 64 - __builtin_clzll(range);
}

inline E57TestField IntegerField(const std::string& name, const std::vector<int64_t>& v, int64_t lo,
                                 int64_t hi) {
  E57TestField f;
  f.xml = "<" + name + " type=\"Integer\" minimum=\"" + std::to_string(lo) + "\" maximum=\"" +
          std::to_string(hi) + "\"/>";
  f.bits = BitsOf(lo, hi);
  for (int64_t x : v) f.raw.push_back(uint64_t(x) - uint64_t(lo));
  return f;
}

inline E57TestField ScaledField(const std::string& name, const std::vector<double>& v, double scale,
                                int64_t lo, int64_t hi) {
  E57TestField f;
  char s[64];
  std::snprintf(s, sizeof(s), "%.17g", scale);
  f.xml = "<" + name + " type=\"ScaledInteger\" minimum=\"" + std::to_string(lo) + "\" maximum=\"" +
          std::to_string(hi) + "\" scale=\"" + s + "\"/>";
  f.bits = BitsOf(lo, hi);
  for (double d : v) f.raw.push_back(uint64_t(std::llround(d / scale)) - uint64_t(lo));
  return f;
}

struct E57TestScan {
  std::string name;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  bool pose = true;
  std::vector<E57TestField> fields;
  size_t records() const { return fields.empty() ? 0 : fields[0].raw.size(); }
};

class E57TestWriter {
 public:
  // Data packets carry at most this many bytes of bytestreams (< 64 KiB).
  explicit E57TestWriter(size_t packet_payload = 20000) : payload_(packet_payload) {}

  void Write(const std::string& path, const std::vector<E57TestScan>& scans) {
    logical_.assign(48, 0);  // the header, filled in last
    std::string data3d;
    for (const E57TestScan& s : scans) data3d += Section(s);
    char xml_head[] =
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<e57Root type=\"Structure\" "
        "xmlns=\"http://www.astm.org/COMMIT/E57/2010-e57-v1.0\">\n"
        "<formatName type=\"String\"><![CDATA[ASTM E57 3D Imaging Data File]]></formatName>\n"
        "<versionMajor type=\"Integer\">1</versionMajor>\n";
    const std::string xml = std::string(xml_head) +
                            "<data3D type=\"Vector\" allowHeterogeneousChildren=\"1\">\n" + data3d +
                            "</data3D>\n</e57Root>\n";
    const uint64_t xml_logical = logical_.size();
    logical_.insert(logical_.end(), xml.begin(), xml.end());
    const uint64_t pages = (logical_.size() + 1019) / 1020;
    logical_.resize(pages * 1020, 0);
    Put<uint64_t>(16, pages * 1024);
    Put<uint64_t>(24, Physical(xml_logical));
    Put<uint64_t>(32, xml.size());
    Put<uint64_t>(40, 1024);
    std::memcpy(logical_.data(), "ASTM-E57", 8);
    Put<uint32_t>(8, 1);
    Put<uint32_t>(12, 0);
    std::string out;
    for (uint64_t p = 0; p < pages; ++p) {
      const uint8_t* page = logical_.data() + p * 1020;
      out.append(reinterpret_cast<const char*>(page), 1020);
      const uint32_t c = TestCrc32c(page, 1020);
      for (int b = 3; b >= 0; --b) out.push_back(char((c >> (8 * b)) & 0xFF));
    }
    std::ofstream(path, std::ios::binary).write(out.data(), std::streamsize(out.size()));
  }

  static uint64_t Physical(uint64_t logical) { return logical / 1020 * 1024 + logical % 1020; }

 private:
  template <class T>
  void Put(size_t at, T v) {
    std::memcpy(logical_.data() + at, &v, sizeof(T));
  }
  template <class T>
  void Append(T v) {
    const size_t at = logical_.size();
    logical_.resize(at + sizeof(T));
    Put(at, v);
  }

  static std::vector<uint8_t> Pack(const E57TestField& f) {
    std::vector<uint8_t> out((f.raw.size() * size_t(f.bits) + 7) / 8, 0);
    uint64_t bit = 0;
    for (uint64_t v : f.raw) {
      for (int b = 0; b < f.bits; ++b, ++bit)
        if ((v >> b) & 1) out[bit / 8] |= uint8_t(1u << (bit % 8));
    }
    return out;
  }

  // The binary section of one scan; returns its data3D XML child.
  std::string Section(const E57TestScan& s) {
    while (logical_.size() % 4) logical_.push_back(0);
    const uint64_t start = logical_.size();
    logical_.resize(start + 32, 0);
    std::vector<std::vector<uint8_t>> streams;
    size_t total = 0;
    for (const E57TestField& f : s.fields) {
      streams.push_back(Pack(f));
      total += streams.back().size();
    }
    // Every stream is cut at the same fraction per packet, so values straddle packets.
    const size_t packets = std::max<size_t>(1, (total + payload_ - 1) / payload_);
    for (size_t p = 0; p < packets; ++p) {
      const size_t at = logical_.size();
      Append<uint8_t>(1);
      Append<uint8_t>(0);
      Append<uint16_t>(0);
      Append<uint16_t>(uint16_t(streams.size()));
      std::vector<std::pair<size_t, size_t>> cuts;
      for (const auto& st : streams) {
        const size_t a = st.size() * p / packets, b = st.size() * (p + 1) / packets;
        cuts.push_back({a, b});
        Append<uint16_t>(uint16_t(b - a));
      }
      for (size_t k = 0; k < streams.size(); ++k)
        logical_.insert(logical_.end(), streams[k].begin() + cuts[k].first,
                        streams[k].begin() + cuts[k].second);
      while ((logical_.size() - at) % 4) logical_.push_back(0);
      Put<uint16_t>(at + 2, uint16_t(logical_.size() - at - 1));
    }
    logical_[start] = 1;
    Put<uint64_t>(start + 8, logical_.size() - start);
    Put<uint64_t>(start + 16, Physical(start + 32));
    std::string x = "<vectorChild type=\"Structure\">\n<name type=\"String\"><![CDATA[" + s.name +
                    "]]></name>\n";
    if (s.pose) {
      char b[512];
      std::snprintf(b, sizeof(b),
                    "<pose type=\"Structure\"><rotation type=\"Structure\">"
                    "<w type=\"Float\">%.17g</w><x type=\"Float\">%.17g</x>"
                    "<y type=\"Float\">%.17g</y><z type=\"Float\">%.17g</z></rotation>"
                    "<translation type=\"Structure\"><x type=\"Float\">%.17g</x>"
                    "<y type=\"Float\">%.17g</y><z type=\"Float\">%.17g</z>"
                    "</translation></pose>\n",
                    s.rotation.w(), s.rotation.x(), s.rotation.y(), s.rotation.z(),
                    s.translation.x(), s.translation.y(), s.translation.z());
      x += b;
    }
    x += "<points type=\"CompressedVector\" fileOffset=\"" + std::to_string(Physical(start)) +
         "\" recordCount=\"" + std::to_string(s.records()) +
         "\">\n<prototype type=\"Structure\">\n";
    for (const E57TestField& f : s.fields) x += f.xml + "\n";
    x += "</prototype>\n<codecs type=\"Vector\" allowHeterogeneousChildren=\"1\"/>\n</points>\n"
         "</vectorChild>\n";
    return x;
  }

  size_t payload_;
  std::vector<uint8_t> logical_;
};

// One PTX scan: points in scanner coordinates ("0 0 0" lines = no return).
struct PtxTestScan {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // scanner -> file
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  size_t columns = 0, rows = 1;
  std::vector<Eigen::Vector3d> local;  // columns * rows, zero = no return
  std::vector<float> intensity;
  std::vector<std::array<uint8_t, 3>> rgb;  // empty: 4 columns
};

inline void WritePtx(const std::string& path, const std::vector<PtxTestScan>& scans) {
  std::ofstream out(path);
  char b[256];
  for (const PtxTestScan& s : scans) {
    out << s.columns << "\n" << s.rows << "\n";
    std::snprintf(b, sizeof(b), "%.9f %.9f %.9f\n", s.position.x(), s.position.y(), s.position.z());
    out << b;
    for (int a = 0; a < 3; ++a) {
      std::snprintf(b, sizeof(b), "%.12f %.12f %.12f\n", s.rotation(0, a), s.rotation(1, a),
                    s.rotation(2, a));
      out << b;
    }
    // Rows of the 4x4 are the images of the axes (p' = p M), then the translation.
    for (int a = 0; a < 3; ++a) {
      std::snprintf(b, sizeof(b), "%.12f %.12f %.12f 0\n", s.rotation(0, a), s.rotation(1, a),
                    s.rotation(2, a));
      out << b;
    }
    std::snprintf(b, sizeof(b), "%.9f %.9f %.9f 1\n", s.position.x(), s.position.y(),
                  s.position.z());
    out << b;
    for (size_t i = 0; i < s.local.size(); ++i) {
      const Eigen::Vector3d& p = s.local[i];
      if (p.isZero()) {
        out << (s.rgb.empty() ? "0 0 0 0.5\n" : "0 0 0 0.5 0 0 0\n");
        continue;
      }
      std::snprintf(b, sizeof(b), "%.6f %.6f %.6f %.4f", p.x(), p.y(), p.z(), s.intensity[i]);
      out << b;
      if (!s.rgb.empty())
        out << " " << int(s.rgb[i][0]) << " " << int(s.rgb[i][1]) << " " << int(s.rgb[i][2]);
      out << "\n";
    }
  }
}

}  // namespace scan2bim::testing
