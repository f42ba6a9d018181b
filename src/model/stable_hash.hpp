#pragma once
// A hash whose value is defined (FNV-1a, 64 bit) rather than left to the standard library, so
// a cache file named by it is found again by a rebuilt binary, another compiler or machine.
#include <cstdint>
#include <cstdio>
#include <string>

namespace chute {

inline std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// 16 hex digits.
inline std::string fnv1a64_hex(const std::string& s) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(fnv1a64(s)));
  return b;
}

}  // namespace chute
