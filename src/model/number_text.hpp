#pragma once
// Numbers as text for every file and message: the shortest decimal form that reads back to the
// same double (std::to_chars), so 0.3 is written "0.3", not 0.29999999999999999 or 0.3000000,
// and 2147483647 as itself, not 2.14748e+09. It lives at the bottom layer because every layer
// writes numbers (measure's tables, io's files, the command line's messages).
#include <charconv>
#include <cmath>
#include <string>

namespace chute {

// Shortest round-trip form; "nan", "inf", "-inf" for the non-finite values.
inline std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// An integer-valued double within the exact range prints without exponent or fraction.
inline std::string integer_text(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 9007199254740992.0)
    return std::to_string(static_cast<long long>(v));
  return number_text(v);
}

}  // namespace chute
