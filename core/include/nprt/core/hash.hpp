#pragma once
// 64-bit FNV-1a (Fowler, Noll, Vo): a fixed, portable hash of bytes, for names and regression
// hashes that must be the same on every platform and run (std::hash promises neither).

#include <cstddef>
#include <cstdint>

namespace nprt {

inline std::uint64_t fnv1a(const void* data, std::size_t bytes) {
  std::uint64_t h = 14695981039346656037ULL; // the offset basis
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ULL; // the FNV prime
  return h;
}

} // namespace nprt
