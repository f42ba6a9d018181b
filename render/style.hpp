#pragma once
// The look shared by pictures and plots: colours, colour maps, fonts.
#include <array>
#include <cstdint>
#include <string>

class vtkTextProperty;

namespace chute {

using Rgb = std::array<std::uint8_t, 3>;

// Categorical colours of the sliding-state picture (colour-blind safe, Okabe–Ito).
constexpr Rgb kColourSliding{213, 94, 0};     // vermillion: at least one sliding contact
constexpr Rgb kColourSticking{0, 114, 178};   // blue: contacts, all sticking
constexpr Rgb kColourNoContact{240, 228, 66}; // yellow: no contact
constexpr Rgb kColourBase{150, 150, 150};     // neutral grey: base grains
constexpr Rgb kColourBackground{255, 255, 255};

// 5.6e6 -> "5.6·10⁶" (plain below 10⁴ and above 10⁻²).
std::string pretty_number(double v);

// Viridis, t in [0, 1] (clamped).
Rgb viridis(double t);
// Curve colours for overlays (cycled).
Rgb curve_colour(std::size_t k);

// A Unicode TrueType font (DejaVu Sans) for θ, μ, φ, χ; "" if none is installed
// (CHUTELAB_FONT overrides the search).
const std::string& unicode_font_file();
// Black text of the given pixel size in that font.
void style_text(vtkTextProperty* p, int size_px, bool bold = false);

}  // namespace chute
