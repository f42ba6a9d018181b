#pragma once
// Drawing on a finished picture: text (through VTK's FreeType text renderer, in the Unicode
// font of style.hpp), shaded discs for legends, arrows, blank canvases and pasting. Used to
// put one title, one legend and one clock on a figure made of several panels.
#include <array>
#include <string>

#include "image.hpp"
#include "style.hpp"

namespace chute {

enum class Anchor { TopLeft, TopCentre, TopRight, MiddleLeft, Centre };

RgbImage blank_image(int width, int height, Rgb colour = kColourBackground);
void paste(RgbImage& dst, const RgbImage& src, int x, int y);

// Text of `size_px` pixels (the font's size, about the height of a capital plus descender)
// placed by its anchor at (x, y); returns the drawn text's width and height in pixels.
std::pair<int, int> draw_text(RgbImage& dst, const std::string& utf8, int x, int y, int size_px,
                              Anchor anchor = Anchor::TopLeft, Rgb colour = {0, 0, 0}, bool bold = false);
// Width and height the text would take.
std::pair<int, int> text_size(const std::string& utf8, int size_px, bool bold = false);

// A disc shaded like a grain under a head light (the legend's symbol).
void draw_disc(RgbImage& dst, int cx, int cy, int radius, Rgb colour);
// A straight arrow from (x0, y0) to its head at (x1, y1), `width` pixels wide.
void draw_arrow(RgbImage& dst, double x0, double y0, double x1, double y1, double width, Rgb colour);

// An arrow straight down labelled g (pictures keep the lab's vertical up) and one along the
// base, down the slope at theta_deg, labelled flow, from (x, y) on; size_px sets the label
// size and the arrows' length (about four labels).
void draw_gravity_and_flow(RgbImage& dst, double theta_deg, double x, double y, int size_px);
// The pixels those arrows and labels cover, {x0, y0, x1, y1} from the anchor (x, y).
std::array<double, 4> gravity_and_flow_extent(double theta_deg, int size_px);

}  // namespace chute
