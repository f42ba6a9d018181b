// Subcommand convert: ChuteLab state files (.h5) <-> LAMMPS data files (atom_style sphere), so
// LAMMPS and LIGGGHTS can start from exactly ChuteLab's grains and back.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "chute/base_builder.hpp"
#include "chute/incline.hpp"
#include "cli/commands.hpp"
#include "cli/options.hpp"
#include "io/h5file.hpp"
#include "io/lammps_data.hpp"
#include "io/run_folder.hpp"
#include "io/state_file.hpp"
#include "run/configure.hpp"
#include "run/exit_codes.hpp"

namespace chute {

namespace fs = std::filesystem;

namespace {

struct ConvertArgs {
  std::string in, out, scene;
  std::vector<std::string> sets;
  std::vector<int> frozen = {2};
  int threads = 1;
  bool force = false;
};

// The grains of a ChuteLab state or grains file, its box, and a line saying what it was.
// A file HDF5 cannot read is bad input (InputError naming it).
Grains read_h5_grains(const std::string& in, Box* box, std::string* what) {
  try {
    const H5File f = H5File::open_read(in);
    const std::string format = f.has_attr("/", "format") ? f.attr_str("/", "format") : "";
    if (format == "chutelab-state") {
      StateMeta meta;
      EngineState s = read_state(in, &meta);
      *box = meta.box;
      char buf[160];
      std::snprintf(buf, sizeof buf, "state at t = %.9g, step %lld, theta = %.6g deg", s.time,
                    static_cast<long long>(s.step), meta.theta_deg);
      *what = buf;
      return std::move(s.grains);
    }
    if (format == "chutelab-grains") {
      *what = "grains file";
      return read_grains(in, box, nullptr);
    }
  } catch (const H5Error& e) {
    throw InputError(e.what());
  }
  throw InputError("'" + in + "' is an HDF5 file but not a ChuteLab state or grains file");
}

int h5_to_data(const ConvertArgs& a) {
  Box box;
  std::string what;
  const Grains g = read_h5_grains(a.in, &box, &what);
  write_lammps_data(a.out, g, box,
                    "LAMMPS data file written by ChuteLab " + std::string(CHUTELAB_VERSION) + " from '" +
                        fs::path(a.in).filename().string() + "' (" + what +
                        "); atom type 1 = flowing grain, type 2 = frozen base grain");
  std::printf("%s -> %s: %zu grains (%zu frozen, type 2), box %.6g x %.6g\n", a.in.c_str(), a.out.c_str(),
              g.size(), g.count_fixed(), box.lx, box.ly);
  return 0;
}

int data_to_h5(const ConvertArgs& a) {
  LammpsTypes types;
  types.frozen = std::set<int>(a.frozen.begin(), a.frozen.end());
  LammpsData d = read_lammps_data(a.in, types);
  // The state holds forces and a pair list, so it needs a contact model: the scene's (or the
  // defaults), with the data file's box.
  std::vector<std::string> sets = a.sets;
  sets.push_back("box.lx=" + std::to_string(d.box.lx));
  sets.push_back("box.ly=" + std::to_string(d.box.ly));
  Scene scene = a.scene.empty() ? Scene::from_string("", sets, "convert") : Scene::from_file(a.scene, sets);
  ChuteConfig cfg = chute_config(scene);
  cfg.box = d.box;  // exact, not the decimal text
  EngineOptions eo;
  eo.threads = a.threads;
  eo.neighbor = cfg.neighbor;
  const std::size_t n = d.grains.size(), nf = d.grains.count_fixed();
  const double z_base = nf ? base_surface_height(d.grains, cfg.box) : 0.0;
  Engine e(std::move(d.grains), cfg.box, cfg.model, eo);
  const double theta = scene.num("flow.theta_deg");
  tilt(e, theta);
  write_state_atomic(a.out, e.state(), StateMeta{cfg.box, theta, z_base, scene.resolved_toml()});
  std::printf("%s -> %s: %zu grains (%zu frozen), box %.6g x %.6g, z_base = %.6g\n", a.in.c_str(),
              a.out.c_str(), n, nf, cfg.box.lx, cfg.box.ly, z_base);
  return 0;
}

bool is_h5_name(const std::string& p) {
  const std::string ext = fs::path(p).extension().string();
  return ext == ".h5" || ext == ".hdf5";
}

int convert(const ConvertArgs& a) {
  try {
    if (fs::exists(a.out) && !a.force) throw InputError("'" + a.out + "' exists; use --force to overwrite it");
    const bool in_h5 = is_hdf5_file(a.in);
    if (in_h5 == is_h5_name(a.out))
      throw InputError("'" + a.in + "' is " + (in_h5 ? "an HDF5 file" : "a data file") + " and '" + a.out +
                       "' would be one too: convert turns a ChuteLab .h5 state into a LAMMPS data file or back");
    return in_h5 ? h5_to_data(a) : data_to_h5(a);
  } catch (...) {
    return report_failure(std::current_exception());
  }
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto a = std::make_shared<ConvertArgs>();
  auto* c = app.add_subcommand(
      "convert", "Convert a ChuteLab state (.h5) to a LAMMPS data file (atom_style sphere) or back");
  c->add_option("in", a->in, "Input: ChuteLab .h5 state/grains file, or LAMMPS data file")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("out", a->out, "Output: a data file (any name but .h5) or a .h5 state")->required();
  c->add_option("--scene", a->scene, "Data -> .h5: the scene whose contact model evaluates the forces")
      ->check(CLI::ExistingFile);
  c->add_option("--set,-s", a->sets, "Data -> .h5: override a scene key (key=value)");
  c->add_option("--frozen-type", a->frozen, "Data -> .h5: atom types that are frozen base grains (default 2)");
  add_threads(c, a->threads, "Threads for the force evaluation");
  c->add_flag("--force", a->force, "Overwrite OUT if it exists");
  c->callback([a] { std::exit(convert(*a)); });
}

}  // namespace chute
