#include "occlusion.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <vtkCamera.h>
#include <vtkMatrix4x4.h>

namespace chute {

namespace {
// Slack, in pixels, against rounding in the rasteriser: discs count as one pixel larger when
// asking what they touch and one pixel smaller when marking what they cover.
constexpr double kSlackPx = 1.0;
}  // namespace

std::vector<std::int32_t> visible_grains(const double* c, const double* r, std::size_t n, vtkCamera* cam,
                                         const ScreenGeometry& scr) {
  vtkMatrix4x4* view = cam->GetViewTransformMatrix();  // world -> camera (looking down -z)
  double m[3][4];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) m[i][j] = view->GetElement(i, j);
  const bool parallel = cam->GetParallelProjection() != 0;
  const double half_h = 0.5 * scr.height;
  // Pixels per world unit: at unit depth (perspective) or everywhere (parallel).
  const double f = parallel ? half_h / cam->GetParallelScale()
                            : half_h / std::tan(0.5 * cam->GetViewAngle() * M_PI / 180.0);
  const double* wc = cam->GetWindowCenter();

  struct Disc {
    double depth, sx, sy, rs;
  };
  std::vector<Disc> d(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double* p = c + 3 * k;
    const double xv = m[0][0] * p[0] + m[0][1] * p[1] + m[0][2] * p[2] + m[0][3];
    const double yv = m[1][0] * p[0] + m[1][1] * p[1] + m[1][2] * p[2] + m[1][3];
    const double zv = m[2][0] * p[0] + m[2][1] * p[1] + m[2][2] * p[2] + m[2][3];
    const double depth = -zv;
    const double s = parallel ? f : (depth > 1e-9 ? f / depth : 0.0);
    d[k] = {depth, 0.5 * scr.width * (1.0 + wc[0]) + xv * s, half_h * (1.0 + wc[1]) + yv * s, r[k] * s};
  }
  std::vector<std::int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return d[a].depth < d[b].depth; });

  const int cell = std::max(1, scr.cell);
  const int gw = (scr.width + cell - 1) / cell, gh = (scr.height + cell - 1) / cell;
  // Depth of the nearest disc covering each cell wholly (+inf: not covered yet).
  std::vector<double> cover(std::size_t(gw) * gh, HUGE_VAL);
  std::vector<std::int32_t> keep;
  for (const std::int32_t k : order) {
    const Disc& q = d[k];
    if (!parallel && q.depth <= 1e-9) {
      keep.push_back(k);  // at or behind the eye: leave it to the clipper
      continue;
    }
    const double reach = q.rs + kSlackPx;
    const int x0 = std::max(0, int(std::floor((q.sx - reach) / cell)));
    const int x1 = std::min(gw - 1, int(std::floor((q.sx + reach) / cell)));
    const int y0 = std::max(0, int(std::floor((q.sy - reach) / cell)));
    const int y1 = std::min(gh - 1, int(std::floor((q.sy + reach) / cell)));
    if (x0 > x1 || y0 > y1) continue;  // entirely off screen
    bool hidden = true;
    for (int y = y0; y <= y1 && hidden; ++y)
      for (int x = x0; x <= x1; ++x)
        if (!(cover[std::size_t(y) * gw + x] < q.depth)) {  // strictly nearer hides
          hidden = false;
          break;
        }
    if (hidden) continue;
    keep.push_back(k);
    // Mark the cells lying wholly inside the (shrunk) disc.
    const double inner = q.rs - kSlackPx;
    if (inner <= 0) continue;
    const double inner2 = inner * inner;
    for (int y = y0; y <= y1; ++y) {
      const double ya = y * cell - q.sy, yb = (y + 1) * cell - q.sy;
      const double yf = std::max(ya * ya, yb * yb);  // farthest edge of the cell
      for (int x = x0; x <= x1; ++x) {
        const double xa = x * cell - q.sx, xb = (x + 1) * cell - q.sx;
        if (std::max(xa * xa, xb * xb) + yf <= inner2) {
          double& cv = cover[std::size_t(y) * gw + x];
          cv = std::min(cv, q.depth);
        }
      }
    }
  }
  std::sort(keep.begin(), keep.end());
  return keep;
}

}  // namespace chute
