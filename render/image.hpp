#pragma once
// An RGB picture in memory (rows top to bottom), as the renderers produce it and the movie
// encoder and PNG writer consume it.
#include <cstdint>
#include <string>
#include <vector>

class vtkRenderWindow;

namespace chute {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, first row = top of the picture

  const std::uint8_t* at(int x, int y) const { return &rgb[3 * (std::size_t(y) * width + x)]; }
};

// The window's last rendered frame.
RgbImage read_window(vtkRenderWindow* win);
// Through VTK's PNG / JPEG writer, atomically (io/output_file.hpp: no half files).
void write_png(const RgbImage& img, const std::string& path);
void write_jpeg(const RgbImage& img, const std::string& path);
// The format the extension names (.png, .jpg, .jpeg); any other is an OutputError.
void write_picture(const RgbImage& img, const std::string& path);
const std::vector<std::string>& picture_extensions();
// The PNG file's bytes, in memory (what a web page is sent).
std::string encode_png(const RgbImage& img);
RgbImage read_png(const std::string& path);

}  // namespace chute
