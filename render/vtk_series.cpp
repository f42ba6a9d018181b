#include "vtk_series.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <vtkIndent.h>
#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkXMLUtilities.h>

#include "render_error.hpp"

namespace chute {

namespace fs = std::filesystem;

Compressor parse_compressor(const std::string& s) {
  if (s == "zlib") return Compressor::ZLib;
  if (s == "lz4") return Compressor::LZ4;
  if (s == "none") return Compressor::None;
  throw std::invalid_argument("unknown compressor '" + s + "' (allowed: zlib, lz4, none)");
}

namespace {

template <class W>
void configure_and_write(W* w, const std::string& path, Compressor c) {
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  const std::string tmp = path + ".tmp";
  w->SetFileName(tmp.c_str());
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();  // raw binary after the XML header
  w->SetHeaderTypeToUInt64();
  switch (c) {
    case Compressor::ZLib:
      w->SetCompressorTypeToZLib();
      w->SetCompressionLevel(1);  // measured: 1.5x faster than the default 5, files 1% larger
      break;
    case Compressor::LZ4: w->SetCompressorTypeToLZ4(); break;
    case Compressor::None: w->SetCompressorTypeToNone(); break;
  }
  if (!w->Write()) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw RenderError("cannot write '" + path + "'");
  }
  fs::rename(tmp, path);
}

std::string index_name(const char* stem, int index, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "vtk/%s_%06d.%s", stem, index, ext);
  return buf;
}

void write_pvd(const std::string& path, const std::vector<SeriesFrame>& frames, bool grains, bool contacts) {
  vtkNew<vtkXMLDataElement> root;
  root->SetName("VTKFile");
  root->SetAttribute("type", "Collection");
  root->SetAttribute("version", "0.1");
  root->SetAttribute("byte_order", "LittleEndian");
  vtkNew<vtkXMLDataElement> coll;
  coll->SetName("Collection");
  root->AddNestedElement(coll);
  auto add = [&](double t, int part, const std::string& file, const char* name) {
    vtkNew<vtkXMLDataElement> e;
    e->SetName("DataSet");
    std::ostringstream ts;
    ts.precision(17);
    ts << t;
    e->SetAttribute("timestep", ts.str().c_str());
    e->SetIntAttribute("part", part);
    e->SetAttribute("name", name);
    e->SetAttribute("file", file.c_str());
    coll->AddNestedElement(e);
  };
  for (const auto& f : frames) {
    if (grains && !f.grains.empty()) add(f.time, 0, f.grains, "grains");
    if (contacts && !f.contacts.empty()) add(f.time, grains ? 1 : 0, f.contacts, "contacts");
  }
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n";
  root->PrintXML(out, vtkIndent());
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << out.str();
    if (!f) throw RenderError("cannot write '" + path + "'");
  }
  fs::rename(tmp, path);
}

}  // namespace

void write_vtu(const std::string& path, vtkUnstructuredGrid* grid, Compressor c) {
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetInputData(grid);
  configure_and_write(w.Get(), path, c);
}

void write_vtp(const std::string& path, vtkPolyData* poly, Compressor c) {
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetInputData(poly);
  configure_and_write(w.Get(), path, c);
}

std::string grains_file(int index) { return index_name("grains", index, "vtu"); }
std::string contacts_file(int index) { return index_name("contacts", index, "vtp"); }

void write_collections(const std::string& run_dir, const std::vector<SeriesFrame>& frames) {
  write_pvd(run_dir + "/run.pvd", frames, true, true);
  write_pvd(run_dir + "/grains.pvd", frames, true, false);
  write_pvd(run_dir + "/contacts.pvd", frames, false, true);
}

std::vector<SeriesFrame> read_series(const std::string& run_dir) {
  std::map<int, SeriesFrame> by_index;
  const std::regex name_re(R"(vtk/(grains|contacts)_(\d+)\.(vtu|vtp))");
  auto note = [&](const std::string& file, double t, bool have_time) {
    std::smatch m;
    if (!std::regex_match(file, m, name_re)) return;
    SeriesFrame& f = by_index[std::stoi(m[2].str())];
    f.index = std::stoi(m[2].str());
    if (have_time) f.time = t;
    (m[1].str() == "grains" ? f.grains : f.contacts) = file;
  };
  const std::string pvd = run_dir + "/run.pvd";
  if (fs::exists(pvd)) {
    vtkXMLDataElement* root = vtkXMLUtilities::ReadElementFromFile(pvd.c_str());
    if (!root) throw RenderError("'" + pvd + "' is not a readable VTK collection file");
    vtkXMLDataElement* coll = root->FindNestedElementWithName("Collection");
    for (int k = 0; coll && k < coll->GetNumberOfNestedElements(); ++k) {
      vtkXMLDataElement* e = coll->GetNestedElement(k);
      double t = 0;
      const char* file = e->GetAttribute("file");
      if (file) note(file, e->GetScalarAttribute("timestep", t) ? t : 0.0, true);
    }
    root->Delete();
  } else if (fs::is_directory(run_dir + "/vtk")) {
    for (const auto& entry : fs::directory_iterator(run_dir + "/vtk"))
      note("vtk/" + entry.path().filename().string(), 0.0, false);
  }
  std::vector<SeriesFrame> out;
  for (auto& [i, f] : by_index) out.push_back(f);
  return out;
}

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::string& path) {
  vtkNew<vtkXMLUnstructuredGridReader> r;
  if (!fs::exists(path) || !r->CanReadFile(path.c_str())) throw RenderError("cannot read '" + path + "'");
  r->SetFileName(path.c_str());
  r->Update();
  vtkSmartPointer<vtkUnstructuredGrid> g = r->GetOutput();
  return g;
}

vtkSmartPointer<vtkPolyData> read_vtp(const std::string& path) {
  vtkNew<vtkXMLPolyDataReader> r;
  if (!fs::exists(path) || !r->CanReadFile(path.c_str())) throw RenderError("cannot read '" + path + "'");
  r->SetFileName(path.c_str());
  r->Update();
  vtkSmartPointer<vtkPolyData> p = r->GetOutput();
  return p;
}

}  // namespace chute
