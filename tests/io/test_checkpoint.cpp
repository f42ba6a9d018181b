// Checkpoint files in-process: an engine continued from a checkpoint repeats the uninterrupted
// trajectory bit for bit; observers' accumulators survive; damaged, foreign or other-version
// files are refused; the last K are kept.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "chute/incline.hpp"
#include "chute/packing.hpp"
#include "engine/engine.hpp"
#include "io/archive_h5.hpp"
#include "io/checkpoint.hpp"
#include "io/file_seal.hpp"
#include "io/state_file.hpp"
#include "measure/observer.hpp"
#include "run_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;
using testing_util::fresh_dir;

// A small frictional chute without the base pour: a fixed floor and 72 grains falling on it
// at 30°, soft enough that they collide, slide and rebuild the neighbour list within 600 steps.
Engine small_engine(int threads) {
  Box box{6.0, 6.0};
  Grains g;
  const double rho = density_for_unit_mean_mass(0.9, 1.1);
  add_floor(g, box, rho);
  std::mt19937_64 rng(11);
  fill_lattice(g, box, FillSpec{72, 1.2, 0.9, 1.1, rho, 0.5}, rng);
  ModelParams m;
  m.k_n = 5.6e3;
  m.k_t = m.k_n * 2.0 / 7.0;
  m.mu = 0.5;
  m.dt = 1e-3;
  EngineOptions eo;
  eo.threads = threads;
  Engine e(std::move(g), box, m, eo);
  tilt(e, 30.0);
  return e;
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expect_identical(const EngineState& a, const EngineState& b) {
  EXPECT_TRUE(same_bytes(a.grains.x, b.grains.x));
  EXPECT_TRUE(same_bytes(a.grains.v, b.grains.v));
  EXPECT_TRUE(same_bytes(a.grains.w, b.grains.w));
  EXPECT_TRUE(same_bytes(a.grains.f, b.grains.f));
  EXPECT_TRUE(same_bytes(a.grains.t, b.grains.t));
  EXPECT_TRUE(same_bytes(a.grains.id, b.grains.id));
  EXPECT_TRUE(same_bytes(a.grains.image_x, b.grains.image_x));
  EXPECT_TRUE(same_bytes(a.list.j, b.list.j));
  EXPECT_TRUE(same_bytes(a.list.start, b.list.start));
  EXPECT_TRUE(same_bytes(a.list.history, b.list.history));
  EXPECT_TRUE(same_bytes(a.list.touching, b.list.touching));
  EXPECT_TRUE(same_bytes(a.list.sliding, b.list.sliding));
  EXPECT_TRUE(same_bytes(a.x_at_build, b.x_at_build));
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof a.time), 0);
  EXPECT_EQ(a.builds, b.builds);
  EXPECT_EQ(std::memcmp(&a.energy, &b.energy, sizeof a.energy), 0);
}

// An observer with accumulators of both kinds (a count and a vector) that changes them at
// every observation, so a lost or doubled sample is visible.
struct CountingObserver : Observer {
  std::string nm;
  double samples = 0;
  std::vector<double> sum_z;
  explicit CountingObserver(std::string n) : nm(std::move(n)) {}
  const char* name() const override { return nm.c_str(); }
  std::int64_t interval() const override { return 10; }
  void observe(const Snapshot& s) override {
    samples += 1;
    sum_z.resize(3, 0.0);
    for (std::size_t i = 0; i < s.grains.size(); ++i) sum_z[i % 3] += s.grains.x[i].z();
  }
  void save(Archive& a) const override {
    a.put("samples", {samples});
    a.put("series/sum_z", sum_z);
  }
  void load(const Archive& a) override {
    samples = a.get("samples").at(0);
    sum_z = a.get("series/sum_z");
  }
};

RunRecord record_for(const Engine& e) {
  RunRecord r;
  r.scene_toml = "seed = 3\n";
  r.seed = 3;
  r.threads = e.threads();
  r.stage = 1;
  r.stage_start_step = e.step() / 2;
  r.stage_end = {"duration"};
  r.box = e.box();
  r.theta_deg = 30.0;  // small_engine's
  r.z_base = 0.5;
  r.base_source = "built";
  r.base_build_s = 1.25;
  r.resumes = 2;
  return r;
}

class CheckpointContinuation : public ::testing::TestWithParam<int> {};

TEST_P(CheckpointContinuation, ContinuesBitForBit) {
  const int threads = GetParam();
  const std::string dir = fresh_dir("ckpt-cont");
  Engine ref = small_engine(threads);
  ref.advance(300);
  ref.advance_recording();  // a recording step must not change the trajectory either
  ref.advance(299);

  Engine first = small_engine(threads);
  first.advance(300);
  CountingObserver obs("counter");
  obs.observe(Snapshot{first.view(), 30.0, 0.5, "x", false});
  const std::string file = dir + "/" + checkpoint_file_name(first.step());
  write_checkpoint(file, first.state(), record_for(first), {&obs});

  CheckpointReader r(file);
  EXPECT_EQ(r.run().threads, threads);
  EXPECT_EQ(r.run().stage, 1);
  EXPECT_EQ(r.run().stage_start_step, 150);
  EXPECT_EQ(r.run().stage_end, std::vector<std::string>{"duration"});
  EXPECT_EQ(r.run().base_source, "built");
  EXPECT_EQ(r.run().resumes, 2);
  EXPECT_EQ(r.run().z_base, 0.5);
  CountingObserver back("counter");
  r.load_all({&back});
  EXPECT_EQ(back.samples, 1.0);
  EXPECT_TRUE(same_bytes(back.sum_z, obs.sum_z));

  Engine cont(std::move(r.state()), first.box(), first.model(), EngineOptions{NeighborOptions{}, threads});
  tilt(cont, 30.0);
  cont.advance(300);
  ASSERT_EQ(ref.step(), 600);
  // The neighbour list was rebuilt in between (so x_at_build and the build count matter).
  EXPECT_GT(ref.neighbor_builds(), first.neighbor_builds());
  expect_identical(ref.state(), cont.state());
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Threads, CheckpointContinuation, ::testing::Values(1, 2));

TEST(Checkpoint, ObserversMustMatch) {
  const std::string dir = fresh_dir("ckpt-obs");
  Engine e = small_engine(1);
  CountingObserver a("a"), b("b");
  const std::string file = dir + "/c.h5";
  write_checkpoint(file, e.state(), record_for(e), {&a, &b});
  CheckpointReader r(file);
  EXPECT_EQ(r.observer_names(), (std::vector<std::string>{"a", "b"}));
  CountingObserver c("c");
  try {
    r.load_all({&a, &c});
    FAIL() << "a checkpoint without observer c was accepted";
  } catch (const CheckpointError& err) {
    EXPECT_NE(std::string(err.what()).find("observers"), std::string::npos) << err.what();
  }
  CountingObserver dup("a");
  EXPECT_THROW(write_checkpoint(dir + "/d.h5", e.state(), record_for(e), {&a, &dup}), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir + "/d.h5"));
  EXPECT_FALSE(fs::exists(dir + "/d.h5.tmp"));  // a failed write leaves nothing behind
  fs::remove_all(dir);
}

std::string refusal(const std::string& file) {
  try {
    CheckpointReader r(file);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

class CheckpointDamage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fresh_dir("ckpt-damage");
    Engine e = small_engine(1);
    e.advance(50);
    file = dir + "/" + checkpoint_file_name(e.step());
    CountingObserver o("counter");
    write_checkpoint(file, e.state(), record_for(e), {&o});
    bytes = testing_util::read_file(file);
    ASSERT_EQ(refusal(file), "");
    // The reader checks what it reads: an impossible protocol position is refused too.
    RunRecord bad = record_for(e);
    bad.stage_start_step = e.step() + 1;
    write_checkpoint(dir + "/bad.h5", e.state(), bad, {&o});
    EXPECT_NE(refusal(dir + "/bad.h5").find("inconsistent"), std::string::npos);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string dir, file, bytes;
};

TEST_F(CheckpointDamage, EveryTruncationIsRefused) {
  for (double frac : {0.0, 0.1, 0.5, 0.9, 0.999}) {
    const std::size_t n = static_cast<std::size_t>(frac * double(bytes.size()));
    testing_util::write_file(file, bytes.substr(0, n));
    EXPECT_NE(refusal(file).find("truncated"), std::string::npos) << "kept " << n << " bytes: " << refusal(file);
  }
  testing_util::write_file(file, bytes.substr(0, bytes.size() - 1));
  EXPECT_NE(refusal(file).find("truncated"), std::string::npos);
}

TEST_F(CheckpointDamage, EveryFlippedByteIsRefused) {
  std::mt19937 rng(5);
  for (int k = 0; k < 40; ++k) {
    std::string b = bytes;
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, b.size() - kSealBytes - 1)(rng);
    b[at] = static_cast<char>(b[at] ^ (1 << (k % 8)));
    testing_util::write_file(file, b);
    EXPECT_NE(refusal(file).find("corrupt"), std::string::npos) << "byte " << at << ": " << refusal(file);
  }
}

TEST_F(CheckpointDamage, OtherFormatVersionIsRefused) {
  unseal_file(file);
  {
    hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    hid_t g = H5Gopen2(f, "/checkpoint", H5P_DEFAULT);
    H5Adelete(g, "format_version");
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(g, "format_version", H5T_NATIVE_INT64, sp, H5P_DEFAULT, H5P_DEFAULT);
    const std::int64_t v = kCheckpointFormatVersion + 98;
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
    H5Sclose(sp);
    H5Gclose(g);
    H5Fclose(f);
  }
  seal_file(file);
  const std::string why = refusal(file);
  EXPECT_NE(why.find("format version " + std::to_string(kCheckpointFormatVersion + 98)), std::string::npos) << why;
}

TEST_F(CheckpointDamage, StateFileIsNotACheckpoint) {
  Engine e = small_engine(1);
  write_state(file, e.state(), StateMeta{e.box(), 30.0, 0.0, ""});
  EXPECT_NE(refusal(file).find("truncated or incomplete"), std::string::npos) << refusal(file);  // unsealed
  seal_file(file);
  EXPECT_NE(refusal(file).find("not a ChuteLab checkpoint"), std::string::npos) << refusal(file);
}

TEST(CheckpointSeal, AppendedBytesAreRefused) {
  const std::string dir = fresh_dir("seal");
  const std::string f = dir + "/x.bin";
  testing_util::write_file(f, std::string(1000, 'a'));
  seal_file(f);
  EXPECT_NO_THROW(verify_seal(f));
  EXPECT_EQ(fs::file_size(f), 1000 + kSealBytes);
  {
    std::ofstream o(f, std::ios::app | std::ios::binary);
    o << "zz";
  }
  EXPECT_THROW(verify_seal(f), SealError);
  fs::remove_all(dir);
}

TEST(CheckpointFiles, NewestFirstAndKeepLastK) {
  const std::string dir = fresh_dir("ckpt-list");
  for (std::int64_t s : {5, 1200, 40, 999999}) testing_util::write_file(dir + "/" + checkpoint_file_name(s), "x");
  testing_util::write_file(dir + "/" + checkpoint_file_name(77) + ".tmp", "partial");
  testing_util::write_file(dir + "/notes.txt", "mine");
  testing_util::write_file(dir + "/ckpt-12.h5", "not ours: wrong pattern");
  auto all = list_checkpoints(dir);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(fs::path(all[0]).filename(), "ckpt-000000999999.h5");
  EXPECT_EQ(fs::path(all[3]).filename(), "ckpt-000000000005.h5");
  prune_checkpoints(dir, 2);
  all = list_checkpoints(dir);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(fs::path(all[1]).filename(), "ckpt-000000001200.h5");
  EXPECT_FALSE(fs::exists(dir + "/" + checkpoint_file_name(77) + ".tmp"));
  EXPECT_TRUE(fs::exists(dir + "/notes.txt"));
  EXPECT_TRUE(fs::exists(dir + "/ckpt-12.h5"));
  fs::remove_all(dir);
}

TEST(H5ArchiveNames, RefusesAbsoluteAndDoubleWrites) {
  const std::string dir = fresh_dir("archive");
  H5File f = H5File::create(dir + "/a.h5");
  H5Archive a(f, "/observers/x");
  a.put("ok/nested", {1.0, 2.0});
  EXPECT_TRUE(a.has("ok/nested"));
  EXPECT_FALSE(a.has("missing"));
  EXPECT_THROW(a.put("ok/nested", {3.0}), H5Error);
  EXPECT_THROW(a.put("/abs", {3.0}), H5Error);
  EXPECT_THROW(a.get("missing"), H5Error);
  EXPECT_EQ(a.get("ok/nested"), (std::vector<double>{1.0, 2.0}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace chute
