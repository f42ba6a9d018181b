#include "vtk_series.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <vtkErrorCode.h>
#include <vtkIndent.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkXMLUtilities.h>

#include "io/output_file.hpp"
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
  write_atomic(path, [&](const std::string& tmp) {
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
      if (w->GetErrorCode() == vtkErrorCode::OutOfDiskSpaceError)
        throw DiskFullError("the disk is full: cannot write '" + path + "'");
      throw RenderError("cannot write '" + path + "'");
    }
  });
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
  write_text_atomic(path, out.str());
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

namespace {
// VTK's readers report a bad file through the output window, in several coloured lines from
// several objects. While a file is read this window takes them instead, and the reader's caller
// turns the first into one plain sentence naming the file.
class CapturingOutputWindow : public vtkOutputWindow {
 public:
  static CapturingOutputWindow* New();
  vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow);
  void DisplayText(const char* text) override {
    if (first.empty() && text) first = text;
  }
  std::string first;
};
vtkStandardNewMacro(CapturingOutputWindow);

// The first line's message without VTK's "ERROR: In file, line N / vtkClass (0x...): " prefix.
std::string plain_reason(const std::string& text) {
  std::string t = text;
  const std::size_t colon = t.rfind("): ");
  if (colon != std::string::npos) t = t.substr(colon + 3);
  std::string out;
  for (char ch : t) {
    if (ch == '\n' || ch == '\r') {
      if (!out.empty()) break;
      continue;
    }
    if (ch == '\x1b' || static_cast<unsigned char>(ch) < 0x20) continue;
    out += ch;
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == '.')) out.pop_back();
  return out;
}

template <class Reader>
void read_or_explain(Reader* r, const std::string& path, const char* what) {
  if (!fs::is_regular_file(path)) throw RenderInputError("cannot read '" + path + "': no such file");
  vtkNew<CapturingOutputWindow> capture;
  vtkSmartPointer<vtkOutputWindow> previous = vtkOutputWindow::GetInstance();
  vtkOutputWindow::SetInstance(capture);
  // VTK 9 also logs each error to stderr (loguru, in colour): silent while the file is read.
  const vtkLogger::Verbosity logged = vtkLogger::GetCurrentVerbosityCutoff();
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  bool ok = r->CanReadFile(path.c_str()) != 0;
  if (ok) {
    r->SetFileName(path.c_str());
    r->Update();
    ok = capture->first.empty() && r->GetErrorCode() == 0;
  }
  vtkOutputWindow::SetInstance(previous);
  vtkLogger::SetStderrVerbosity(logged);
  if (!ok) {
    const std::string why = plain_reason(capture->first);
    throw RenderInputError("cannot read '" + path + "': it is not a complete VTK XML " + what + " file" +
                      (why.empty() ? std::string() : " (VTK: " + why + ")"));
  }
}
}  // namespace

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::string& path) {
  vtkNew<vtkXMLUnstructuredGridReader> r;
  read_or_explain(r.Get(), path, "unstructured grid (.vtu)");
  vtkSmartPointer<vtkUnstructuredGrid> g = r->GetOutput();
  return g;
}

vtkSmartPointer<vtkPolyData> read_vtp(const std::string& path) {
  vtkNew<vtkXMLPolyDataReader> r;
  read_or_explain(r.Get(), path, "poly data (.vtp)");
  vtkSmartPointer<vtkPolyData> p = r->GetOutput();
  return p;
}

}  // namespace chute
