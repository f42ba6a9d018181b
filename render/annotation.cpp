#include "annotation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>
#include <vtkStdString.h>
#include <vtkTextRenderer.h>

#include "render_error.hpp"

namespace chute {

namespace {
void put(RgbImage& img, int x, int y, Rgb c, double alpha) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height || alpha <= 0) return;
  std::uint8_t* p = &img.rgb[3 * (std::size_t(y) * img.width + x)];
  const double a = std::min(1.0, alpha);
  for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(std::lround(p[k] * (1 - a) + c[k] * a));
}

void text_property(vtkTextProperty* p, int size_px, bool bold) {
  style_text(p, size_px, bold);
  const std::string bold_font = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
  if (bold && std::filesystem::exists(bold_font)) p->SetFontFile(bold_font.c_str());
}

// The text as an RGBA image (VTK's rows bottom to top) and its extent.
vtkSmartPointer<vtkImageData> render_text(const std::string& utf8, int size_px, bool bold, int dims[2]) {
  vtkNew<vtkTextProperty> prop;
  text_property(prop, size_px, bold);
  auto data = vtkSmartPointer<vtkImageData>::New();
  if (!vtkTextRenderer::GetInstance()->RenderString(prop, vtkStdString(utf8), data, dims, 72))
    throw RenderError("cannot draw the text '" + utf8 + "'");
  return data;
}
}  // namespace

RgbImage blank_image(int width, int height, Rgb colour) {
  RgbImage img;
  img.width = width;
  img.height = height;
  img.rgb.resize(std::size_t(width) * height * 3);
  for (std::size_t i = 0; i < img.rgb.size(); i += 3) std::memcpy(&img.rgb[i], colour.data(), 3);
  return img;
}

void paste(RgbImage& dst, const RgbImage& src, int x0, int y0) {
  for (int y = 0; y < src.height; ++y) {
    if (y0 + y < 0 || y0 + y >= dst.height) continue;
    const int x_from = std::max(0, -x0), x_to = std::min(src.width, dst.width - x0);
    if (x_to <= x_from) continue;
    std::memcpy(&dst.rgb[3 * (std::size_t(y0 + y) * dst.width + x0 + x_from)], src.at(x_from, y),
                std::size_t(x_to - x_from) * 3);
  }
}

std::pair<int, int> text_size(const std::string& utf8, int size_px, bool bold) {
  if (utf8.empty()) return {0, 0};
  int dims[2] = {0, 0};
  render_text(utf8, size_px, bold, dims);
  return {dims[0], dims[1]};
}

std::pair<int, int> draw_text(RgbImage& dst, const std::string& utf8, int x, int y, int size_px, Anchor anchor,
                              Rgb colour, bool bold) {
  if (utf8.empty()) return {0, 0};
  int dims[2] = {0, 0};
  vtkSmartPointer<vtkImageData> data = render_text(utf8, size_px, bold, dims);
  int ext[6];
  data->GetExtent(ext);
  const int w = ext[1] - ext[0] + 1, h = ext[3] - ext[2] + 1;
  int x0 = x, y0 = y;
  if (anchor == Anchor::TopCentre || anchor == Anchor::Centre) x0 -= dims[0] / 2;
  if (anchor == Anchor::TopRight) x0 -= dims[0];
  if (anchor == Anchor::MiddleLeft || anchor == Anchor::Centre) y0 -= dims[1] / 2;
  const auto* px = static_cast<const unsigned char*>(data->GetScalarPointer());
  const int nc = data->GetNumberOfScalarComponents();
  for (int row = 0; row < std::min(h, dims[1]); ++row)
    for (int col = 0; col < std::min(w, dims[0]); ++col) {
      // The text's top row is the image's last.
      const unsigned char* q = px + nc * (std::size_t(dims[1] - 1 - row) * w + col);
      put(dst, x0 + col, y0 + row, colour, (nc == 4 ? q[3] : q[0]) / 255.0);
    }
  return {dims[0], dims[1]};
}

void draw_disc(RgbImage& dst, int cx, int cy, int radius, Rgb c) {
  for (int y = -radius; y <= radius; ++y)
    for (int x = -radius; x <= radius; ++x) {
      const double rho2 = (x * x + y * y) / double(radius * radius);
      if (rho2 > 1) continue;
      const double shade = 0.25 + 0.75 * std::sqrt(1 - rho2);
      put(dst, cx + x, cy + y, Rgb{std::uint8_t(c[0] * shade), std::uint8_t(c[1] * shade), std::uint8_t(c[2] * shade)},
          std::min(1.0, (1 - std::sqrt(rho2)) * radius));  // soft edge of about a pixel
    }
}

void draw_arrow(RgbImage& dst, double x0, double y0, double x1, double y1, double width, Rgb c) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  if (len <= 0) return;
  const double ux = (x1 - x0) / len, uy = (y1 - y0) / len;  // along, and across: (-uy, ux)
  const double head = std::min(len * 0.45, 3.2 * width), half_head = 1.6 * width;
  const int bx0 = int(std::floor(std::min(x0, x1) - 2 * width)), bx1 = int(std::ceil(std::max(x0, x1) + 2 * width));
  const int by0 = int(std::floor(std::min(y0, y1) - 2 * width)), by1 = int(std::ceil(std::max(y0, y1) + 2 * width));
  for (int y = by0; y <= by1; ++y)
    for (int x = bx0; x <= bx1; ++x) {
      const double dx = x + 0.5 - x0, dy = y + 0.5 - y0;
      const double s = dx * ux + dy * uy, d = std::fabs(-dx * uy + dy * ux);
      const bool shaft = s >= 0 && s <= len - head && d <= width / 2;
      const bool tip = s > len - head && s <= len && d <= half_head * (len - s) / head;
      if (shaft || tip) put(dst, x, y, c, 1.0);
    }
}

namespace {
// Where the two arrows and their labels go, from the anchor (x, y): shared by the drawing and
// its extent, so the extent is the drawing's.
struct ArrowLayout {
  double L, w, fx, fy, ex, ey;  // arrow length, width; the flow arrow from (fx, fy) to (ex, ey)
  double gx, gy, lx, ly;        // top-left corners of the "g" and "flow" labels
  ArrowLayout(double theta_deg, double x, double y, int fs) {
    const double th = theta_deg * M_PI / 180.0;
    L = 3.8 * fs;
    w = std::max(3.0, 0.24 * fs);
    fx = x + 1.6 * fs;
    fy = y + L + 0.6 * fs;
    ex = fx + 1.4 * L * std::cos(th);
    ey = fy + 1.4 * L * std::sin(th);
    gx = x + 0.6 * fs;
    gy = y + 0.3 * L;
    lx = fx + 0.25 * L;
    ly = fy - 1.3 * fs + 0.25 * L * std::sin(th);
  }
};
}  // namespace

void draw_gravity_and_flow(RgbImage& img, double theta_deg, double x, double y, int fs) {
  const ArrowLayout a(theta_deg, x, y, fs);
  const Rgb ink{40, 40, 40};
  draw_arrow(img, x, y, x, y + a.L, a.w, ink);
  draw_text(img, "g", int(a.gx), int(a.gy), fs, Anchor::TopLeft, ink);
  draw_arrow(img, a.fx, a.fy, a.ex, a.ey, a.w, kColourSticking);
  draw_text(img, "flow", int(a.lx), int(a.ly), fs, Anchor::TopLeft, kColourSticking);
}

std::array<double, 4> gravity_and_flow_extent(double theta_deg, int fs) {
  const ArrowLayout a(theta_deg, 0.0, 0.0, fs);
  const double head = 1.6 * a.w;  // half the arrow head's width
  const auto [gw, gh] = text_size("g", fs);
  const auto [lw, lh] = text_size("flow", fs);
  std::array<double, 4> e{-head, 0.0, head, a.L};
  const auto grow = [&](double x0, double y0, double x1, double y1) {
    e = {std::min(e[0], x0), std::min(e[1], y0), std::max(e[2], x1), std::max(e[3], y1)};
  };
  grow(std::min(a.fx, a.ex) - head, std::min(a.fy, a.ey) - head, std::max(a.fx, a.ex) + head, std::max(a.fy, a.ey) + head);
  grow(a.gx, a.gy, a.gx + gw, a.gy + gh);
  grow(a.lx, a.ly, a.lx + lw, a.ly + lh);
  return e;
}

}  // namespace chute
