#include "image.hpp"

#include <cstring>
#include <filesystem>

#include <vtkErrorCode.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkJPEGWriter.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include "io/output_file.hpp"
#include "render_error.hpp"

namespace chute {

RgbImage read_window(vtkRenderWindow* win) {
  const int* size = win->GetSize();
  RgbImage img;
  img.width = size[0];
  img.height = size[1];
  vtkNew<vtkUnsignedCharArray> px;
  win->GetPixelData(0, 0, img.width - 1, img.height - 1, 0, px, 0);
  if (px->GetNumberOfTuples() != vtkIdType(img.width) * img.height || px->GetNumberOfComponents() != 3)
    throw RenderError("could not read the rendered image back");
  img.rgb.resize(std::size_t(img.width) * img.height * 3);
  const std::size_t row = std::size_t(img.width) * 3;
  const unsigned char* src = px->GetPointer(0);
  for (int y = 0; y < img.height; ++y)  // OpenGL rows start at the bottom
    std::memcpy(&img.rgb[std::size_t(y) * row], src + std::size_t(img.height - 1 - y) * row, row);
  return img;
}

namespace {
vtkSmartPointer<vtkImageData> to_vtk(const RgbImage& img) {
  auto data = vtkSmartPointer<vtkImageData>::New();
  data->SetDimensions(img.width, img.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<unsigned char*>(data->GetScalarPointer());
  const std::size_t row = std::size_t(img.width) * 3;
  for (int y = 0; y < img.height; ++y)  // VTK images start at the bottom too
    std::memcpy(dst + std::size_t(img.height - 1 - y) * row, &img.rgb[std::size_t(y) * row], row);
  return data;
}
}  // namespace

std::string encode_png(const RgbImage& img) {
  vtkNew<vtkPNGWriter> w;
  w->WriteToMemoryOn();
  w->SetInputData(to_vtk(img));
  w->Write();
  vtkUnsignedCharArray* out = w->GetResult();
  if (w->GetErrorCode() != 0 || !out) throw RenderError("cannot encode a PNG picture");
  return std::string(reinterpret_cast<const char*>(out->GetPointer(0)), std::size_t(out->GetNumberOfTuples()));
}

void write_png(const RgbImage& img, const std::string& path) {
  const auto data = to_vtk(img);
  write_atomic(path, [&](const std::string& tmp) {
    vtkNew<vtkPNGWriter> w;
    w->SetFileName(tmp.c_str());
    w->SetInputData(data);
    w->Write();
    if (w->GetErrorCode() == vtkErrorCode::OutOfDiskSpaceError)
      throw DiskFullError("the disk is full: cannot write '" + path + "'");
    if (w->GetErrorCode() != 0) throw RenderError("cannot write '" + path + "'");
  });
}

void write_jpeg(const RgbImage& img, const std::string& path) {
  const auto data = to_vtk(img);
  write_atomic(path, [&](const std::string& tmp) {
    vtkNew<vtkJPEGWriter> w;
    w->SetFileName(tmp.c_str());
    w->SetInputData(data);
    w->SetQuality(92);
    w->ProgressiveOff();
    w->Write();
    if (w->GetErrorCode() != 0) throw RenderError("cannot write '" + path + "'");
  });
}

const std::vector<std::string>& picture_extensions() {
  static const std::vector<std::string> e = {".png", ".jpg", ".jpeg"};
  return e;
}

void write_picture(const RgbImage& img, const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == ".png") return write_png(img, path);
  if (ext == ".jpg" || ext == ".jpeg") return write_jpeg(img, path);
  throw OutputError("picture '" + path + "' has the extension '" + ext + "'; allowed: .png, .jpg, .jpeg");
}

RgbImage read_png(const std::string& path) {
  vtkNew<vtkPNGReader> r;
  if (!r->CanReadFile(path.c_str())) throw RenderError("'" + path + "' is not a readable PNG file");
  r->SetFileName(path.c_str());
  r->Update();
  vtkImageData* data = r->GetOutput();
  int dims[3];
  data->GetDimensions(dims);
  const int nc = data->GetNumberOfScalarComponents();
  RgbImage img;
  img.width = dims[0];
  img.height = dims[1];
  img.rgb.resize(std::size_t(img.width) * img.height * 3);
  auto* src = static_cast<unsigned char*>(data->GetScalarPointer());
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c)
        img.rgb[3 * (std::size_t(y) * img.width + x) + c] =
            src[nc * (std::size_t(img.height - 1 - y) * img.width + x) + (nc >= 3 ? c : 0)];
  return img;
}

}  // namespace chute
