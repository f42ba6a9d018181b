#pragma once
// The run folder's ParaView files: vtk/grains_NNNNNN.vtu, vtk/contacts_NNNNNN.vtp (VTK XML,
// binary appended, compressed) and the collections run.pvd (both series, parts 0 and 1),
// grains.pvd and contacts.pvd (one series each), listing every frame with its time.
#include <string>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

namespace chute {

enum class Compressor { ZLib, LZ4, None };
Compressor parse_compressor(const std::string& s);  // "zlib", "lz4", "none"

// Atomic: written to a temporary name, then renamed.
void write_vtu(const std::string& path, vtkUnstructuredGrid* grid, Compressor c);
void write_vtp(const std::string& path, vtkPolyData* poly, Compressor c);

struct SeriesFrame {
  int index = 0;          // NNNNNN of the file names
  double time = 0;
  std::string grains;     // file paths relative to the run folder ("" = not written)
  std::string contacts;
};

std::string grains_file(int index);    // "vtk/grains_000012.vtu"
std::string contacts_file(int index);  // "vtk/contacts_000012.vtp"

// Writes run.pvd, grains.pvd and contacts.pvd in run_dir (atomically).
void write_collections(const std::string& run_dir, const std::vector<SeriesFrame>& frames);

// The frames of a run folder, from run.pvd (or, without it, from the files in vtk/), by index.
std::vector<SeriesFrame> read_series(const std::string& run_dir);

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::string& path);
vtkSmartPointer<vtkPolyData> read_vtp(const std::string& path);

}  // namespace chute
