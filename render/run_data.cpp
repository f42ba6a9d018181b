#include "run_data.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <vtkAbstractArray.h>
#include <vtkDataArray.h>
#include <vtkDelimitedTextReader.h>
#include <vtkNew.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include "render_error.hpp"

namespace chute {

namespace fs = std::filesystem;

const std::vector<double>* Columns::get(const std::string& name) const {
  auto it = numbers.find(name);
  return it == numbers.end() ? nullptr : &it->second;
}

Columns read_csv(const std::string& path) {
  if (!fs::exists(path)) throw RenderError("no file '" + path + "'");
  vtkNew<vtkDelimitedTextReader> r;
  r->SetFileName(path.c_str());
  r->SetHaveHeaders(true);
  r->SetFieldDelimiterCharacters(",");
  r->SetDetectNumericColumns(true);
  r->SetForceDouble(true);
  r->SetTrimWhitespacePriorToNumericConversion(true);
  r->Update();
  vtkTable* t = r->GetOutput();
  Columns c;
  c.rows = std::size_t(t->GetNumberOfRows());
  for (vtkIdType k = 0; k < t->GetNumberOfColumns(); ++k) {
    vtkAbstractArray* a = t->GetColumn(k);
    const std::string name = a->GetName() ? a->GetName() : "";
    c.names.push_back(name);
    if (auto* d = vtkDataArray::SafeDownCast(a)) {
      auto& v = c.numbers[name];
      v.resize(c.rows);
      for (vtkIdType i = 0; i < vtkIdType(c.rows); ++i) v[i] = d->GetTuple1(i);
    } else if (auto* s = vtkStringArray::SafeDownCast(a)) {
      auto& v = c.texts[name];
      for (vtkIdType i = 0; i < vtkIdType(c.rows); ++i) v.push_back(s->GetValue(i));
    }
  }
  if (c.names.empty()) throw RenderError("'" + path + "' has no columns");
  return c;
}

RunData load_run(const std::string& dir) {
  RunData d;
  d.dir = dir;
  d.name = fs::path(dir).lexically_normal().filename().string();
  if (d.name.empty() || d.name == ".") d.name = fs::path(dir).lexically_normal().parent_path().filename().string();
  const std::string sp = dir + "/summary.json";
  if (fs::exists(sp)) {
    try {
      std::ifstream f(sp);
      f >> d.summary;
    } catch (const std::exception& e) {
      d.summary = nlohmann::json::object();
      d.notes.push_back("summary.json unreadable: " + std::string(e.what()));
    }
  } else {
    d.summary = nlohmann::json::object();
    d.notes.push_back("no summary.json");
  }
  for (auto [file, slot] : {std::pair{"profiles.csv", &d.profiles}, std::pair{"timeseries.csv", &d.timeseries}}) {
    const std::string p = dir + "/" + file;
    if (!fs::exists(p)) {
      d.notes.push_back(std::string("no ") + file);
      continue;
    }
    try {
      *slot = read_csv(p);
    } catch (const std::exception& e) {
      d.notes.push_back(std::string(file) + " unreadable: " + e.what());
    }
  }
  return d;
}

double summary_number(const nlohmann::json& s, const std::string& path) {
  const nlohmann::json* j = &s;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!j->is_object() || !j->contains(key)) return NAN;
    j = &(*j)[key];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return j->is_number() ? j->get<double>() : NAN;
}

}  // namespace chute
