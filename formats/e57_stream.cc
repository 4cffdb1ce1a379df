#include "internal/e57_stream.h"

#include <algorithm>
#include <cstring>

#include "internal/bytes.h"
#include "scan2bim/core/error.h"

namespace scan2bim::formats::internal {
namespace {

// Unconsumed bytestream bytes allowed across packets. libE57Format interleaves
// the streams packet by packet, so a few KiB suffice; a file that puts one
// stream far ahead of the others is refused rather than buffered whole.
constexpr size_t kMaxBufferedBytes = size_t(64) << 20;
constexpr size_t kPad = 16;  // zero bytes after the data, for 16-byte loads

enum PacketType : uint8_t { kIndexPacket = 0, kDataPacket = 1, kEmptyPacket = 2 };

// One bytestream: the LSB-first bit sequence of one field's values.
class BitStream {
 public:
  void Append(const uint8_t* p, size_t n) {
    const size_t drop = bit_ / 8;
    if (drop > 0) {
      std::memmove(buf_.data(), buf_.data() + drop, bytes_ - drop);
      bytes_ -= drop;
      bit_ -= drop * 8;
    }
    buf_.resize(bytes_ + n + kPad);
    std::memcpy(buf_.data() + bytes_, p, n);
    bytes_ += n;
    std::memset(buf_.data() + bytes_, 0, kPad);
  }
  uint64_t Available(int bits) const {
    return bits == 0 ? UINT64_MAX : (bytes_ * 8 - bit_) / uint64_t(bits);
  }
  size_t buffered() const { return bytes_; }
  // The next `bits` bits (1..64) as an unsigned integer.
  uint64_t Take(int bits) {
    unsigned __int128 v;
    std::memcpy(&v, buf_.data() + bit_ / 8, sizeof(v));
    const uint64_t out = uint64_t(v >> (bit_ % 8));
    bit_ += uint64_t(bits);
    return bits == 64 ? out : out & ((uint64_t(1) << bits) - 1);
  }

 private:
  std::vector<uint8_t> buf_;
  size_t bytes_ = 0;
  uint64_t bit_ = 0;
};

double Decode(const E57Field& f, uint64_t raw) {
  if (f.kind == E57Field::Kind::kFloat) {
    if (f.bits == 32) {
      float v;
      uint32_t u = uint32_t(raw);
      std::memcpy(&v, &u, 4);
      return v;
    }
    double v;
    std::memcpy(&v, &raw, 8);
    return v;
  }
  const int64_t value = int64_t(uint64_t(f.minimum) + raw);
  return f.kind == E57Field::Kind::kInteger ? double(value) : double(value) * f.scale + f.offset;
}

class ScanDecoder {
 public:
  ScanDecoder(E57Pages* pages, const E57Scan& scan, size_t index)
      : pages_(pages),
        scan_(scan),
        index_(index),
        streams_(scan.fields.size()),
        columns_(scan.fields.size()) {}

  [[noreturn]] void Fail(const std::string& cause) const {
    throw Error("read", pages_->path(), "E57 scan " + std::to_string(index_) + ": " + cause);
  }

  void Run(const E57Batch& batch) {
    if (scan_.record_count == 0) return;
    if (scan_.fields.empty()) Fail("the prototype has no fields");
    bool any_bits = false;
    for (const E57Field& f : scan_.fields) any_bits |= f.bits > 0;
    if (!any_bits) Fail("every prototype field has a single value; no bytestream to read");
    uint64_t pos = 0, end = 0;
    SectionBounds(&pos, &end);
    std::vector<uint8_t> packet(65536);
    while (done_ < scan_.record_count) {
      if (end - pos < 4) {
        Fail("truncated compressed vector: " + std::to_string(done_) + " of " +
             std::to_string(scan_.record_count) + " records before the section ends");
      }
      pages_->Read(pos, 4, packet.data());
      const uint8_t type = packet[0];
      const size_t length = size_t(LoadLE<uint16_t>(packet.data() + 2)) + 1;
      if (length > end - pos) {
        Fail("packet at logical offset " + std::to_string(pos) + " (" + std::to_string(length) +
             " bytes) overruns its section");
      }
      if (type == kDataPacket) {
        pages_->Read(pos, length, packet.data());
        DataPacket(packet.data(), length, pos);
        Emit(batch);
      } else if (type != kIndexPacket && type != kEmptyPacket) {
        Fail("unknown packet type " + std::to_string(type) + " at logical offset " +
             std::to_string(pos));
      }
      pos += length;
    }
  }

 private:
  void SectionBounds(uint64_t* data, uint64_t* end) {
    const uint64_t start = pages_->ToLogical(scan_.file_offset, "compressed vector");
    uint8_t h[32];
    pages_->Read(start, 32, h);
    if (h[0] != 1) Fail("the section at fileOffset is not a compressed vector section");
    const uint64_t length = LoadLE<uint64_t>(h + 8);
    const uint64_t data_phys = LoadLE<uint64_t>(h + 16);
    if (length < 32 || length > pages_->logical_size() - start) {
      Fail("compressed vector section length " + std::to_string(length) +
           " runs past the end of the file");
    }
    *data = pages_->ToLogical(data_phys, "data packet");
    *end = start + length;
    if (*data < start + 32 || *data >= *end) Fail("data packets lie outside their section");
  }

  void DataPacket(const uint8_t* p, size_t length, uint64_t pos) {
    if (length < 6) Fail("data packet shorter than its header");
    const size_t count = LoadLE<uint16_t>(p + 4);
    if (count != streams_.size()) {
      Fail("data packet at logical offset " + std::to_string(pos) + " has " +
           std::to_string(count) + " bytestreams, the prototype " +
           std::to_string(streams_.size()) + " fields");
    }
    size_t at = 6 + 2 * count;
    if (at > length) Fail("data packet header overruns its packet");
    for (size_t k = 0; k < count; ++k) {
      const size_t n = LoadLE<uint16_t>(p + 6 + 2 * k);
      if (n > length - at) {
        Fail("bytestream " + std::to_string(k) + " of the data packet at logical offset " +
             std::to_string(pos) + " overruns its packet");
      }
      streams_[k].Append(p + at, n);
      at += n;
      if (streams_[k].buffered() > kMaxBufferedBytes) {
        Fail("bytestream " + scan_.fields[k].name + " runs more than 64 MiB ahead of the others");
      }
    }
  }

  void Emit(const E57Batch& batch) {
    uint64_t n = scan_.record_count - done_;
    for (size_t k = 0; k < streams_.size(); ++k)
      n = std::min(n, streams_[k].Available(scan_.fields[k].bits));
    if (n == 0) return;
    for (size_t k = 0; k < streams_.size(); ++k) {
      const E57Field& f = scan_.fields[k];
      std::vector<double>& col = columns_[k];
      col.resize(n);
      if (f.bits == 0) {
        std::fill(col.begin(), col.end(), Decode(f, 0));
      } else {
        for (uint64_t i = 0; i < n; ++i) col[i] = Decode(f, streams_[k].Take(f.bits));
      }
    }
    done_ += n;
    batch(size_t(n), columns_);
  }

  E57Pages* pages_;
  const E57Scan& scan_;
  size_t index_;
  std::vector<BitStream> streams_;
  std::vector<std::vector<double>> columns_;
  uint64_t done_ = 0;
};

}  // namespace

void DecodeE57Scan(E57Pages* pages, const E57Scan& scan, size_t index, const E57Batch& batch) {
  ScanDecoder(pages, scan, index).Run(batch);
}

}  // namespace scan2bim::formats::internal
