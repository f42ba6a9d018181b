#include "io/state_file.hpp"

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <utility>

#include "chute/incline.hpp"
#include "io/h5file.hpp"

namespace chute {

namespace {
std::vector<double> flat(const std::vector<Vec3>& a) {
  std::vector<double> o(3 * a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c) o[3 * i + c] = a[i][c];
  return o;
}
std::vector<Vec3> unflat(const std::vector<double>& a) {
  std::vector<Vec3> o(a.size() / 3);
  for (std::size_t i = 0; i < o.size(); ++i) o[i] = Vec3(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
  return o;
}

void write_grains_group(H5File& f, const Grains& g) {
  f.group("/grains");
  f.write("/grains/id", g.id);
  f.write("/grains/position", flat(g.x), 3);
  f.write("/grains/velocity", flat(g.v), 3);
  f.write("/grains/angular_velocity", flat(g.w), 3);
  f.write("/grains/force", flat(g.f), 3);
  f.write("/grains/torque", flat(g.t), 3);
  f.write("/grains/radius", g.r);
  f.write("/grains/mass", g.m);
  f.write("/grains/fixed", g.fixed);
  std::vector<std::int32_t> img(2 * g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    img[2 * i] = g.image_x[i];
    img[2 * i + 1] = g.image_y[i];
  }
  f.write("/grains/image", img, 2);
  f.attr("/grains", "count", static_cast<std::int64_t>(g.size()));
  // Units as profiles.h5 gives them: each dataset's own "unit" attribute, in the paper's.
  for (const auto& [path, unit] : std::initializer_list<std::pair<const char*, const char*>>{
           {"/grains/id", "1"},
           {"/grains/position", "d"},
           {"/grains/velocity", "sqrt(g d)"},
           {"/grains/angular_velocity", "sqrt(g/d)"},
           {"/grains/force", "m g"},
           {"/grains/torque", "m g d"},
           {"/grains/radius", "d"},
           {"/grains/mass", "m"},
           {"/grains/fixed", "1"},
           {"/grains/image", "box lengths"}})
    f.attr(path, "unit", std::string(unit));
}

bool finite3(const std::vector<Vec3>& a) {
  for (const auto& v : a)
    if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z())) return false;
  return true;
}

// Every dataset's size is checked against the grain count before anything is allocated for
// it, and every value that could make the engine misbehave is checked (defensive reading).
Grains read_grains_group(const H5File& f) {
  const auto n64 = f.attr_i64("/grains", "count");
  if (n64 < 0 || n64 > (1LL << 30)) throw H5Error("implausible grain count " + std::to_string(n64));
  const std::size_t n = static_cast<std::size_t>(n64);
  Grains g;
  g.id = f.read_i32("/grains/id", n);  // a wrong count fails here, before the big arrays
  g.x = unflat(f.read_f64("/grains/position", 3 * n));
  g.v = unflat(f.read_f64("/grains/velocity", 3 * n));
  g.w = unflat(f.read_f64("/grains/angular_velocity", 3 * n));
  g.r = f.read_f64("/grains/radius", n);
  g.m = f.read_f64("/grains/mass", n);
  g.fixed = f.read_u8("/grains/fixed", n);
  if (f.exists("/grains/force")) {
    g.f = unflat(f.read_f64("/grains/force", 3 * n));
    g.t = unflat(f.read_f64("/grains/torque", 3 * n));
  } else {
    g.f.assign(n, Vec3::Zero());
    g.t.assign(n, Vec3::Zero());
  }
  g.image_x.assign(n, 0);
  g.image_y.assign(n, 0);
  if (f.exists("/grains/image")) {
    auto img = f.read_i32("/grains/image", 2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      g.image_x[i] = img[2 * i];
      g.image_y[i] = img[2 * i + 1];
    }
  }
  if (!finite3(g.x) || !finite3(g.v) || !finite3(g.w) || !finite3(g.f) || !finite3(g.t))
    throw H5Error("a grain has a non-finite position, velocity, force or torque");
  g.inv_m.resize(n);
  g.inv_I.resize(n);
  std::vector<std::uint8_t> seen(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(g.r[i] > 0) || !(g.m[i] > 0) || !std::isfinite(g.r[i]) || !std::isfinite(g.m[i]))
      throw H5Error("grain " + std::to_string(i) + " has a non-positive or non-finite radius or mass");
    if (g.fixed[i] > 1) throw H5Error("grain " + std::to_string(i) + " has a fixed flag other than 0 or 1");
    if (g.id[i] < 0 || static_cast<std::size_t>(g.id[i]) >= n || seen[g.id[i]]++)
      throw H5Error("grain ids are not a permutation of 0..N-1");
    g.inv_m[i] = g.fixed[i] ? 0.0 : 1.0 / g.m[i];
    g.inv_I[i] = g.fixed[i] ? 0.0 : 1.0 / (0.4 * g.m[i] * g.r[i] * g.r[i]);
  }
  return g;
}
}  // namespace

void write_state(const std::string& path, const EngineState& s, const StateMeta& meta) {
  H5File f = H5File::create(path);
  write_state(f, s, meta);
  f.flush();
}

void write_state(H5File& f, const EngineState& s, const StateMeta& meta) {
  f.attr("/", "format", std::string("chutelab-state"));
  f.attr("/", "format_version", kStateFormatVersion);
  f.attr("/", "chutelab_version", std::string(CHUTELAB_VERSION));
  f.attr("/", "time", s.time);
  f.attr("/", "step", static_cast<std::int64_t>(s.step));
  f.attr("/", "theta_deg", meta.theta_deg);
  f.attr("/", "lx", meta.box.lx);
  f.attr("/", "ly", meta.box.ly);
  f.attr("/", "z_base", meta.z_base);
  f.attr("/", "neighbor_builds", static_cast<std::int64_t>(s.builds));
  f.attr("/", "gravity_work", s.energy.gravity_work);
  f.attr("/", "diss_normal", s.energy.diss_normal);
  f.attr("/", "diss_tangential", s.energy.diss_tangential);
  f.attr("/", "diss_sliding", s.energy.diss_sliding);
  f.attr("/", "scene", meta.scene_toml);
  f.attr("/", "units", std::string("lengths d, times sqrt(d/g), velocities sqrt(g d), masses m (mean grain mass), "
                                   "forces m g, energies m g d; each dataset's unit attribute names its own"));
  write_grains_group(f, s.grains);
  f.write("/grains/position_at_build", flat(s.x_at_build), 3);
  f.attr("/grains/position_at_build", "unit", std::string("d"));
  const auto& L = s.list;
  f.group("/pairs");
  f.attr("/pairs", "count", static_cast<std::int64_t>(L.size()));
  f.attr("/pairs", "history_size", static_cast<std::int64_t>(L.history_size));
  f.write("/pairs/start", L.start);
  f.write("/pairs/j", L.j);
  f.write("/pairs/sx", L.sx);
  f.write("/pairs/sy", L.sy);
  f.write("/pairs/touching", L.touching);
  f.write("/pairs/sliding", L.sliding);
  f.write("/pairs/history", L.history, L.history_size ? L.history_size : 1);
  // Convenience view for h5py users: touching contacts by grain id.
  std::vector<std::int32_t> ci, cj;
  std::vector<std::uint8_t> cs;
  std::vector<double> ch;
  for (std::size_t i = 0; i + 1 < L.start.size(); ++i)
    for (auto p = L.start[i]; p < L.start[i + 1]; ++p)
      if (L.touching[p]) {
        ci.push_back(s.grains.id[i]);
        cj.push_back(s.grains.id[L.j[p]]);
        cs.push_back(L.sliding[p]);
        for (int k = 0; k < 3; ++k) ch.push_back(L.history_size ? L.history[p * L.history_size + k] : 0.0);
      }
  f.group("/contacts");
  f.write("/contacts/id_i", ci);
  f.write("/contacts/id_j", cj);
  f.write("/contacts/sliding", cs);
  f.write("/contacts/tangential_displacement", ch, 3);
  f.attr("/contacts/tangential_displacement", "unit", std::string("d"));
}

EngineState read_state(const std::string& path, StateMeta* meta) {
  H5File f = H5File::open_read(path);
  return read_state(f, path, meta);
}

EngineState read_state(const H5File& f, const std::string& path, StateMeta* meta) {
  if (!f.has_attr("/", "format") || f.attr_str("/", "format") != "chutelab-state")
    throw H5Error("'" + path + "' is not a ChuteLab state file");
  const auto ver = f.attr_i64("/", "format_version");
  if (ver != kStateFormatVersion)
    throw H5Error("'" + path + "' has state format version " + std::to_string(ver) +
                  ", this ChuteLab reads version " + std::to_string(kStateFormatVersion));
  EngineState s;
  s.time = f.attr_f64("/", "time");
  s.step = f.attr_i64("/", "step");
  const double theta_deg = f.attr_f64("/", "theta_deg");
  s.gravity = incline_gravity(theta_deg);  // exactly the vector the state's forces include
  s.builds = f.attr_i64("/", "neighbor_builds");
  s.energy.gravity_work = f.attr_f64("/", "gravity_work");
  s.energy.diss_normal = f.attr_f64("/", "diss_normal");
  s.energy.diss_tangential = f.attr_f64("/", "diss_tangential");
  s.energy.diss_sliding = f.attr_f64("/", "diss_sliding");
  s.grains = read_grains_group(f);
  const std::size_t n = s.grains.size();
  s.x_at_build = unflat(f.read_f64("/grains/position_at_build", 3 * n));
  auto& L = s.list;
  const auto np64 = f.attr_i64("/pairs", "count");
  const auto hs = f.attr_i64("/pairs", "history_size");
  if (np64 < 0 || np64 > (1LL << 31) || (hs != 0 && hs != 3))
    throw H5Error("'" + path + "': implausible pair count or history size");
  const std::size_t np = static_cast<std::size_t>(np64);
  L.history_size = static_cast<int>(hs);
  L.start = f.read_i32("/pairs/start", n + 1);
  L.j = f.read_i32("/pairs/j", np);
  L.sx = f.read_i8("/pairs/sx", np);
  L.sy = f.read_i8("/pairs/sy", np);
  L.touching = f.read_u8("/pairs/touching", np);
  L.sliding = f.read_u8("/pairs/sliding", np);
  L.history = f.read_f64("/pairs/history", hs ? np * hs : np);
  if (!hs) L.history.clear();
  if (L.start.front() != 0 || static_cast<std::size_t>(L.start.back()) != np)
    throw H5Error("'" + path + "': pair list offsets are inconsistent");
  for (std::size_t i = 0; i < n; ++i)
    if (L.start[i] > L.start[i + 1]) throw H5Error("'" + path + "': pair list offsets decrease");
  for (std::size_t i = 0; i < n; ++i)
    for (auto p = L.start[i]; p < L.start[i + 1]; ++p)
      if (L.j[p] < 0 || static_cast<std::size_t>(L.j[p]) >= n || static_cast<std::size_t>(L.j[p]) == i)
        throw H5Error("'" + path + "': pair partner out of range");
  for (std::size_t p = 0; p < np; ++p)
    if (L.sx[p] < -1 || L.sx[p] > 1 || L.sy[p] < -1 || L.sy[p] > 1 || L.touching[p] > 1 || L.sliding[p] > 1)
      throw H5Error("'" + path + "': pair image shift or contact flag out of range");
  for (double h : L.history)
    if (!std::isfinite(h)) throw H5Error("'" + path + "': non-finite contact history");
  if (!finite3(s.x_at_build)) throw H5Error("'" + path + "': non-finite position at the last neighbour build");
  if (s.step < 0 || !std::isfinite(s.time) || !std::isfinite(theta_deg) || s.builds < 0)
    throw H5Error("'" + path + "': implausible clock (step, time, inclination or build count)");
  if (meta) {
    meta->box.lx = f.attr_f64("/", "lx");
    meta->box.ly = f.attr_f64("/", "ly");
    meta->theta_deg = theta_deg;
    meta->z_base = f.attr_f64("/", "z_base");
    meta->scene_toml = f.attr_str("/", "scene");
    if (!(meta->box.lx > 0) || !(meta->box.ly > 0) || !std::isfinite(meta->box.lx) ||
        !std::isfinite(meta->box.ly) || !std::isfinite(meta->z_base))
      throw H5Error("'" + path + "': implausible box or base height");
  }
  return s;
}

void write_grains(const std::string& path, const Grains& g, const Box& box, double z_top) {
  H5File f = H5File::create(path);
  f.attr("/", "format", std::string("chutelab-grains"));
  f.attr("/", "format_version", kStateFormatVersion);
  f.attr("/", "lx", box.lx);
  f.attr("/", "ly", box.ly);
  f.attr("/", "z_top", z_top);
  write_grains_group(f, g);
  f.flush();
}

Grains read_grains(const std::string& path, Box* box, double* z_top) {
  H5File f = H5File::open_read(path);
  if (!f.has_attr("/", "format") || f.attr_str("/", "format") != "chutelab-grains")
    throw H5Error("'" + path + "' is not a ChuteLab grains file");
  if (box) {
    box->lx = f.attr_f64("/", "lx");
    box->ly = f.attr_f64("/", "ly");
  }
  if (z_top) *z_top = f.attr_f64("/", "z_top");
  return read_grains_group(f);
}

}  // namespace chute
