#pragma once
// Which grains can show in a picture. Grains are drawn as flat impostor discs facing the
// camera at their centre's depth (vtkPointGaussianMapper), so a grain is hidden exactly when
// every pixel of its disc is covered by discs nearer the camera. Testing that on a coarse
// coverage grid, front to back, lets the renderer send only the visible grains (the surface
// layers of a dense flow, a small fraction of them) to the software rasteriser. Conservative:
// a grain is dropped only if it cannot change a single pixel.
#include <cstdint>
#include <vector>

class vtkCamera;

namespace chute {

struct ScreenGeometry {
  int width = 0, height = 0;  // pixels
  int cell = 2;               // side of a coverage cell, pixels
};

// centres: 3 doubles per grain; returns the indices of grains that may be visible, ascending.
std::vector<std::int32_t> visible_grains(const double* centres, const double* radii, std::size_t n,
                                         vtkCamera* camera, const ScreenGeometry& screen);

}  // namespace chute
