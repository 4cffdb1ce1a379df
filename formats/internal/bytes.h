// Unaligned, endian-explicit loads and stores for the binary readers/writers.
#pragma once

#include <cstdint>
#include <cstring>

namespace scan2bim::formats::internal {

template <class T>
inline T LoadNative(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

template <class T>
inline T ByteSwap(T v) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (size_t i = 0; i < sizeof(T) / 2; ++i) {
    uint8_t t = b[i];
    b[i] = b[sizeof(T) - 1 - i];
    b[sizeof(T) - 1 - i] = t;
  }
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// All supported hosts are little-endian (checked in mapped_file.cc).
template <class T>
inline T LoadLE(const uint8_t* p) {
  return LoadNative<T>(p);
}

template <class T>
inline T LoadBE(const uint8_t* p) {
  return ByteSwap(LoadNative<T>(p));
}

template <class T>
inline void StoreLE(uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

}  // namespace scan2bim::formats::internal
