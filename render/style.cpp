#include "style.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <vtkTextProperty.h>

namespace chute {

std::string pretty_number(double v) {
  char buf[64];
  if (v != 0 && (std::abs(v) >= 1e4 || std::abs(v) < 1e-2)) {
    const int e = int(std::floor(std::log10(std::abs(v))));
    const double m = v / std::pow(10.0, e);
    static const char* sup[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    std::string es = e < 0 ? "⁻" : "";
    for (char ch : std::to_string(std::abs(e))) es += sup[ch - '0'];
    std::snprintf(buf, sizeof buf, "%.3g·10", m);
    return buf + es;
  }
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

Rgb viridis(double t) {
  // Nine samples of matplotlib's viridis, linearly interpolated.
  static const double k[9][3] = {{68, 1, 84},    {71, 45, 123},  {59, 82, 139},   {44, 114, 142}, {33, 145, 140},
                                 {39, 173, 129}, {92, 200, 99}, {170, 220, 50}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 8.0;
  const int i = std::min(7, int(t));
  const double f = t - i;
  Rgb c;
  for (int j = 0; j < 3; ++j) c[j] = std::uint8_t(std::lround(k[i][j] + f * (k[i + 1][j] - k[i][j])));
  return c;
}

Rgb curve_colour(std::size_t k) {
  static const Rgb p[] = {{0, 114, 178}, {213, 94, 0},  {0, 158, 115}, {204, 121, 167},
                          {86, 180, 233}, {230, 159, 0}, {0, 0, 0},     {120, 120, 120},
                          // two more, so the paper's nine-mu sweep has no colour twice
                          {136, 34, 85},  {153, 153, 51}};
  return p[k % (sizeof p / sizeof p[0])];
}

const std::string& unicode_font_file() {
  static const std::string f = [] {
    if (const char* e = std::getenv("CHUTELAB_FONT"); e && std::filesystem::exists(e)) return std::string(e);
    for (const char* c : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                          "/usr/share/fonts/dejavu/DejaVuSans.ttf",
                          "/usr/share/fonts/TTF/DejaVuSans.ttf"})
      if (std::filesystem::exists(c)) return std::string(c);
    return std::string();
  }();
  return f;
}

void style_text(vtkTextProperty* p, int size_px, bool bold) {
  if (!unicode_font_file().empty()) {
    p->SetFontFamily(VTK_FONT_FILE);
    p->SetFontFile(unicode_font_file().c_str());
  }
  p->SetFontSize(std::max(6, size_px));
  p->SetColor(0, 0, 0);
  p->SetBold(bold);
  p->SetItalic(false);
  p->SetShadow(false);
}

}  // namespace chute
