#pragma once
// Numbers for printed tables: a measured value to the precision its uncertainty supports.
// (Files keep every digit: model/number_text.hpp.)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace chute {

// v rounded at the `digits`-th significant digit of its uncertainty `err` (0.58342 with err
// 0.0042: "0.5834"; 3.0512 with err 0.21: "3.05"; 1234.5 with err 56: "1230"); six significant
// digits when err is not a positive number.
inline std::string number_to_error(double v, double err, int digits = 2) {
  char b[64];
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  if (!(std::isfinite(err) && err > 0)) {
    std::snprintf(b, sizeof b, "%.6g", v);
  } else {
    const int place = static_cast<int>(std::floor(std::log10(err))) - (digits - 1);  // 10^place: the last digit kept
    if (place >= 0) {
      const double unit = std::pow(10.0, place);
      std::snprintf(b, sizeof b, "%.0f", std::round(v / unit) * unit);
    } else {
      std::snprintf(b, sizeof b, "%.*f", std::min(-place, 17), v);
    }
  }
  std::string s = b;
  if (s[0] == '-' && std::strtod(s.c_str(), nullptr) == 0.0) s.erase(0, 1);  // no "-0.00"
  return s;
}

}  // namespace chute
