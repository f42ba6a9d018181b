#pragma once
// Horizontal bins along z, measured from the base surface (Snapshot::z_base). Bin k covers
// [z_lo + k w, z_lo + (k+1) w); z_lo is a whole number of bins below the base surface, so
// z = 0 is always a bin edge. The number of bins grows with what is observed.
#include <algorithm>
#include <cmath>

namespace chute {

struct DepthBins {
  double width = 0.25;  // d
  double z_lo = -1.5;   // d, lower edge of bin 0 (a multiple of width, <= 0)

  // below: how far under the base surface the bins reach (rounded up to whole bins).
  static DepthBins make(double width, double below) {
    DepthBins b;
    b.width = width;
    b.z_lo = -std::ceil(below / width - 1e-9) * width;
    return b;
  }
  // Index of the bin holding z (may be < 0 or beyond the current count).
  int index(double z) const { return static_cast<int>(std::floor((z - z_lo) / width)); }
  double lo(int k) const { return z_lo + k * width; }
  double hi(int k) const { return z_lo + (k + 1) * width; }
  double centre(int k) const { return z_lo + (k + 0.5) * width; }
  int first_above_base() const { return static_cast<int>(std::lround(-z_lo / width)); }
};

}  // namespace chute
