// LAMMPS data files (io/lammps_data): a written file reads back as the same grains, bit for
// bit, and `chutelab convert` turns a state into a data file and back without changing a grain.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/engine.hpp"
#include "io/lammps_data.hpp"
#include "io/run_folder.hpp"
#include "io/state_file.hpp"
#include "measure_fixtures.hpp"
#include "test_util.hpp"

using namespace chute;
namespace fs = std::filesystem;

namespace {

// A small periodic gas with frozen grains below it, wrapped images, and spins.
Grains sample_grains() {
  Grains g = tu::random_gas(40, 8.0, 7.0, 6.0, 0.7, 11);
  const double rho = density_for_unit_mean_mass(0.9, 1.1);
  for (int k = 0; k < 6; ++k) g.add(Vec3(1.2 * k + 0.3, 0.5 * k + 0.4, -0.2), 0.45 + 0.01 * k, rho, true);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!g.fixed[i]) g.w[i] = Vec3(0.1 * double(i % 5), -0.03 * double(i), 0.7);
    g.image_x[i] = int(i % 3) - 1;
    g.image_y[i] = -int(i % 2);
  }
  return g;
}

std::string temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("chutelab-lammps-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

void expect_same_grains(const Grains& a, const Grains& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("grain " + std::to_string(i));
    EXPECT_EQ(a.x[i], b.x[i]);
    EXPECT_EQ(a.v[i], b.v[i]);
    EXPECT_EQ(a.w[i], b.w[i]);
    EXPECT_EQ(a.r[i], b.r[i]);
    EXPECT_EQ(a.fixed[i], b.fixed[i]);
    EXPECT_EQ(a.id[i], b.id[i]);
    EXPECT_EQ(a.image_x[i], b.image_x[i]);
    EXPECT_EQ(a.image_y[i], b.image_y[i]);
    // The file holds the density, so the mass comes back through rho * volume.
    EXPECT_NEAR(a.m[i], b.m[i], 1e-14 * a.m[i]);
  }
}

}  // namespace

TEST(LammpsData, WrittenFileReadsBackTheSameGrains) {
  const std::string dir = temp_dir("roundtrip");
  const Grains g = sample_grains();
  const Box box{8.0, 7.0};
  write_lammps_data(dir + "/g.data", g, box, "round trip");
  const LammpsData d = read_lammps_data(dir + "/g.data");
  EXPECT_EQ(d.title, "round trip");
  EXPECT_EQ(d.box.lx, box.lx);
  EXPECT_EQ(d.box.ly, box.ly);
  EXPECT_EQ(d.grains.count_fixed(), 6u);
  expect_same_grains(g, d.grains);
  // Frozen grains read back frozen and still: infinite mass, no velocity.
  for (std::size_t i = 0; i < d.grains.size(); ++i)
    if (d.grains.fixed[i]) {
      EXPECT_EQ(d.grains.inv_m[i], 0.0);
      EXPECT_EQ(d.grains.v[i], Vec3::Zero());
    }
  EXPECT_FALSE(is_hdf5_file(dir + "/g.data"));
  fs::remove_all(dir);
}

TEST(LammpsData, OtherFrozenTypesAreHonoured) {
  const std::string dir = temp_dir("types");
  write_lammps_data(dir + "/g.data", sample_grains(), Box{8.0, 7.0}, "types");
  LammpsTypes none;
  none.frozen = {};
  EXPECT_EQ(read_lammps_data(dir + "/g.data", none).grains.count_fixed(), 0u);
  fs::remove_all(dir);
}

TEST(LammpsData, BadFileIsRefusedNamingTheLine) {
  const std::string dir = temp_dir("bad");
  write_lammps_data(dir + "/g.data", sample_grains(), Box{8.0, 7.0}, "bad");
  std::ifstream in(dir + "/g.data");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("\n1 1 ");  // the first atom line: break its diameter
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 5, "\n1 1 x");
  std::ofstream(dir + "/bad.data") << text;
  try {
    (void)read_lammps_data(dir + "/bad.data");
    FAIL() << "a broken atom line was accepted";
  } catch (const LammpsDataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(dir + "/bad.data"), std::string::npos) << m;
    EXPECT_NE(m.find("line"), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

// state.h5 -> data -> state.h5 through the command: the grains are unchanged, and a second
// conversion of the same file is refused without --force (exit 2, nothing changed).
TEST(LammpsData, ConvertRoundTripKeepsEveryGrain) {
  const std::string dir = temp_dir("convert");
  Grains g = sample_grains();
  for (std::size_t i = 0; i < g.size(); ++i) g.x[i].z() += 1.0;  // above the frozen layer
  const Box box{8.0, 7.0};
  {
    Engine e(g, box, tu::model(1e5, 0.9, 0.5), tu::options());
    write_state_atomic(dir + "/state.h5", e.state(), StateMeta{box, 0.0, 0.0, ""});
  }
  const EngineState before = read_state(dir + "/state.h5");
  ASSERT_EQ(chute::testing::run_chutelab("convert " + dir + "/state.h5 " + dir + "/g.data"), 0);
  ASSERT_EQ(chute::testing::run_chutelab("convert " + dir + "/g.data " + dir + "/back.h5"), 0);
  StateMeta meta;
  const EngineState after = read_state(dir + "/back.h5", &meta);
  EXPECT_EQ(meta.box.lx, box.lx);
  EXPECT_EQ(meta.box.ly, box.ly);
  expect_same_grains(before.grains, after.grains);
  const auto mtime = fs::last_write_time(dir + "/g.data");
  EXPECT_EQ(chute::testing::run_chutelab("convert " + dir + "/state.h5 " + dir + "/g.data"), 2);
  EXPECT_EQ(fs::last_write_time(dir + "/g.data"), mtime);
  fs::remove_all(dir);
}
