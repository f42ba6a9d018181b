// Writes the seed corpora of the checkpoint and state fuzzers: small, valid files of every
// kind the readers accept (frictional and frictionless, with and without observers).
// Usage: make_fuzz_corpus CHECKPOINT_DIR STATE_DIR   (run by scripts/fuzz.sh when empty)
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "chute/incline.hpp"
#include "engine/engine.hpp"
#include "io/checkpoint.hpp"
#include "io/file_seal.hpp"
#include "io/state_file.hpp"
#include "measure/observer.hpp"

namespace {
struct Saved : chute::Observer {
  const char* name() const override { return "profiles"; }
  std::int64_t interval() const override { return 1; }
  void observe(const chute::Snapshot&) override {}
  void save(chute::Archive& a) const override {
    a.put("samples", {3.0});
    a.put("series/sum_z", {1.0, 2.0, 3.0});
  }
};

chute::Engine engine(double mu) {
  chute::Grains g;
  const double rho = 6.0 / M_PI;
  for (int k = 0; k < 4; ++k) g.add(chute::Vec3(1.0 + 1.5 * k, 1.0, 0.0), 0.5, rho, true);
  for (int k = 0; k < 5; ++k) g.add(chute::Vec3(1.0 + 1.2 * k, 1.2, 0.95), 0.5, rho, false);
  chute::ModelParams m;
  m.k_n = 1e3;
  m.k_t = 300;
  m.mu = mu;
  m.dt = 1e-3;
  chute::Engine e(std::move(g), chute::Box{6.0, 6.0}, m, chute::EngineOptions{});
  chute::tilt(e, 20);
  e.advance(20);
  return e;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s CHECKPOINT_DIR STATE_DIR\n", argv[0]);
    return 2;
  }
  const std::string cdir = argv[1], sdir = argv[2];
  Saved obs;
  for (double mu : {0.5, 0.0}) {
    chute::Engine e = engine(mu);
    chute::RunRecord r;
    r.scene_toml = "seed = 1\n[box]\nlx = 6.0\nly = 6.0\n";
    r.seed = 1;
    r.box = e.box();
    r.theta_deg = 20.0;  // engine()'s
    r.stage = 1;
    r.stage_start_step = 10;
    r.stage_end = {"duration"};
    r.base_source = "built";
    const std::string tag = mu > 0 ? "friction" : "frictionless";
    chute::write_checkpoint(cdir + "/" + tag + "-observer.h5", e.state(), r, {&obs});
    r.stage = 0;
    r.stage_end.clear();
    chute::write_checkpoint(cdir + "/" + tag + "-plain.h5", e.state(), r, {});
    chute::write_state(sdir + "/" + tag + "-state.h5", e.state(), chute::StateMeta{e.box(), 20.0, 0.5, r.scene_toml});
    // The same checkpoint without its seal, prefixed "SEAL": fuzz_checkpoint seals it itself.
    const std::string plain = cdir + "/" + tag + "-observer.h5";
    std::ifstream in(plain, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bytes.resize(bytes.size() - chute::kSealBytes);
    std::ofstream(cdir + "/" + tag + "-harness-sealed.bin", std::ios::binary) << "SEAL" << bytes;
  }
  return 0;
}
