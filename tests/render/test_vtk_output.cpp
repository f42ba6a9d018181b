// ParaView files: what is written reads back (VTK's own readers) with every array, the right
// counts and the state's values; periodic contacts have the documented geometry; the
// collections list every frame; writing them leaves the trajectory unchanged.
#include "test_paths.hpp"
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUtilities.h>

#include "grain_dataset.hpp"
#include "io/state_file.hpp"
#include "output_observers.hpp"
#include "render_fixture.hpp"
#include "vtk_series.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("chutelab_vtk_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A state whose index order differs from id order (as after the engine's re-sorting).
struct Shuffled : testing::SixGrains {
  Shuffled() {
    std::vector<std::int32_t> perm = {3, 5, 0, 4, 1, 2};
    grains.permute(perm);
    // Index of old grain k is now where perm holds k.
    std::vector<int> where(perm.size());
    for (std::size_t k = 0; k < perm.size(); ++k) where[perm[k]] = int(k);
    for (auto& c : contacts) c.i = where[c.i], c.j = where[c.j];
    A = where[A], B = where[B], C = where[C], D = where[D], E = where[E], F = where[F];
  }
};

TEST(VtkOutput, GrainsReadBackWithTheStatesValues) {
  Shuffled s;
  const fs::path dir = fresh_dir("grains");
  for (Compressor c : {Compressor::ZLib, Compressor::LZ4, Compressor::None}) {
    const std::string path = (dir / "g.vtu").string();
    write_vtu(path, grains_dataset(s.snapshot(), 10.0), c);
    auto g = read_vtu(path);
    ASSERT_EQ(g->GetNumberOfPoints(), 6);
    ASSERT_EQ(g->GetNumberOfCells(), 6);
    vtkPointData* pd = g->GetPointData();
    for (const char* a : {"id", "radius", "velocity", "angular_velocity", "coordination", "sliding_contacts",
                          "sliding_fraction", "fixed", "sliding_state"})
      ASSERT_NE(pd->GetArray(a), nullptr) << a;
    EXPECT_EQ(pd->GetArray("velocity")->GetNumberOfComponents(), 3);
    // Written in id order; every value is the state's, bit for bit.
    for (vtkIdType k = 0; k < 6; ++k) {
      const int id = int(pd->GetArray("id")->GetTuple1(k));
      EXPECT_EQ(id, k);
      int i = -1;
      for (std::size_t m = 0; m < s.grains.size(); ++m)
        if (s.grains.id[m] == id) i = int(m);
      ASSERT_GE(i, 0);
      double p[3];
      g->GetPoint(k, p);
      for (int d = 0; d < 3; ++d) {
        EXPECT_EQ(p[d], s.grains.x[i][d]);
        EXPECT_EQ(pd->GetArray("velocity")->GetComponent(k, d), s.grains.v[i][d]);
        EXPECT_EQ(pd->GetArray("angular_velocity")->GetComponent(k, d), s.grains.w[i][d]);
      }
      EXPECT_EQ(pd->GetArray("radius")->GetTuple1(k), s.grains.r[i]);
      EXPECT_EQ(pd->GetArray("fixed")->GetTuple1(k), s.grains.fixed[i]);
    }
    // Contact counts by grain (ids 0..5 are F, A, B, C, D, E as built).
    const double coord[6] = {0, 1, 1, 1, 1, 0}, sliding[6] = {0, 1, 1, 0, 0, 0};
    const double frac[6] = {0, 1, 1, 0, 0, 0};
    const double state[6] = {kStateBase, kStateSliding, kStateSliding, kStateSticking, kStateSticking, kStateNoContact};
    for (int k = 0; k < 6; ++k) {
      EXPECT_EQ(pd->GetArray("coordination")->GetTuple1(k), coord[k]) << k;
      EXPECT_EQ(pd->GetArray("sliding_contacts")->GetTuple1(k), sliding[k]) << k;
      EXPECT_EQ(pd->GetArray("sliding_fraction")->GetTuple1(k), frac[k]) << k;
      EXPECT_EQ(pd->GetArray("sliding_state")->GetTuple1(k), state[k]) << k;
    }
    const FrameMeta m = read_frame_meta(g);
    EXPECT_EQ(m.time, 12.5);
    EXPECT_EQ(m.step, 125000);
    EXPECT_EQ(m.theta_deg, 24.0);
    EXPECT_EQ(m.mu, 0.5);
    EXPECT_EQ(m.k_n, 5.6e3);
    EXPECT_EQ(m.h_nominal, 10.0);
    EXPECT_EQ(m.lx, 12.0);
    EXPECT_EQ(m.ly, 6.0);
  }
  fs::remove_all(dir);
}

TEST(VtkOutput, ContactsReadBackWithTheStatesValues) {
  Shuffled s;
  const fs::path dir = fresh_dir("contacts");
  const std::string path = (dir / "c.vtp").string();
  write_vtp(path, contacts_dataset(s.snapshot(), 10.0), Compressor::ZLib);
  auto p = read_vtp(path);
  ASSERT_EQ(p->GetNumberOfCells(), 2);
  ASSERT_EQ(p->GetNumberOfLines(), 2);
  vtkCellData* cd = p->GetCellData();
  for (const char* a : {"normal_force", "tangential_force", "mobilized_friction", "sliding", "overlap", "id_i", "id_j", "periodic"})
    ASSERT_NE(cd->GetArray(a), nullptr) << a;
  for (vtkIdType k = 0; k < 2; ++k) {
    const ContactRecord& c = s.contacts[k];
    EXPECT_EQ(cd->GetArray("normal_force")->GetTuple1(k), c.fn);
    EXPECT_EQ(cd->GetArray("tangential_force")->GetTuple1(k), c.ft.norm());
    EXPECT_EQ(cd->GetArray("overlap")->GetTuple1(k), c.overlap);
    EXPECT_EQ(cd->GetArray("sliding")->GetTuple1(k), c.sliding);
    EXPECT_EQ(cd->GetArray("id_i")->GetTuple1(k), s.grains.id[c.i]);
    EXPECT_EQ(cd->GetArray("id_j")->GetTuple1(k), s.grains.id[c.j]);
    EXPECT_EQ(cd->GetArray("periodic")->GetTuple1(k), 0);
  }
  // |F_t| / (mu |F_n|): 1 / (0.5 * 2) and 0.5 / (0.5 * 4).
  EXPECT_DOUBLE_EQ(cd->GetArray("mobilized_friction")->GetTuple1(0), 1.0);
  EXPECT_DOUBLE_EQ(cd->GetArray("mobilized_friction")->GetTuple1(1), 0.25);
  // The line joins the two centres.
  double a[3], b[3];
  p->GetPoint(0, a);
  p->GetPoint(1, b);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(a[d], s.grains.x[s.contacts[0].i][d]);
    EXPECT_EQ(b[d], s.grains.x[s.contacts[0].j][d]);
  }
  fs::remove_all(dir);
}

TEST(VtkOutput, PeriodicContactIsDrawnToTheNearestImage) {
  // Grain i just inside x = 0, grain j just inside x = lx and y = ly: they touch across the
  // corner. The line runs from i to j's image at (x_j - lx, y_j - ly), a length equal to the
  // centre distance (0.98), poking out of the box by less than one diameter.
  testing::ConstructedState s;
  s.box.lx = 10.0;
  s.box.ly = 8.0;
  const int i = int(s.add(0.2, 0.1, 2.0, 0.5, false));
  const int j = int(s.add(10.0 - 0.49, 8.0 - 0.5, 2.0, 0.5, false));
  s.touch(i, j, false, 1.0, 0.1, -1, -1);
  const double dist = s.contacts[0].overlap;  // sanity: they do overlap
  ASSERT_GT(dist, 0.0);
  const fs::path dir = fresh_dir("periodic");
  const std::string path = (dir / "c.vtp").string();
  write_vtp(path, contacts_dataset(s.snapshot(), 1.0), Compressor::ZLib);
  auto p = read_vtp(path);
  ASSERT_EQ(p->GetNumberOfCells(), 1);
  double a[3], b[3];
  p->GetPoint(0, a);
  p->GetPoint(1, b);
  EXPECT_EQ(a[0], 0.2);
  EXPECT_EQ(a[1], 0.1);
  EXPECT_DOUBLE_EQ(b[0], 10.0 - 0.49 - 10.0);
  EXPECT_DOUBLE_EQ(b[1], 8.0 - 0.5 - 8.0);
  EXPECT_EQ(b[2], 2.0);
  const double len = std::hypot(a[0] - b[0], a[1] - b[1]);
  EXPECT_NEAR(len, std::hypot(0.69, 0.6), 1e-12);
  EXPECT_NEAR(len, 1.0 - dist, 1e-12);  // = r_i + r_j - overlap
  EXPECT_EQ(p->GetCellData()->GetArray("periodic")->GetTuple1(0), 1);
  fs::remove_all(dir);
}

TEST(VtkOutput, ObserverWritesSeriesAndCollections) {
  testing::SixGrains s;
  const fs::path dir = fresh_dir("observer");
  VtkOutputOptions o;
  o.interval = 10;
  o.h_nominal = 10.0;
  VtkOutputObserver obs(dir.string(), o);
  EXPECT_TRUE(obs.needs_contacts());
  for (int k = 0; k < 3; ++k) {
    s.time = 1.0 + k;
    obs.observe(s.snapshot());
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(fs::exists(dir / grains_file(k))) << k;
    EXPECT_TRUE(fs::exists(dir / contacts_file(k))) << k;
  }
  EXPECT_EQ(grains_file(2), "vtk/grains_000002.vtu");
  // No temporary files left.
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  // run.pvd: both parts of each frame, with times.
  vtkXMLDataElement* root = vtkXMLUtilities::ReadElementFromFile((dir / "run.pvd").c_str());
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* coll = root->FindNestedElementWithName("Collection");
  ASSERT_NE(coll, nullptr);
  ASSERT_EQ(coll->GetNumberOfNestedElements(), 6);
  double t = 0;
  int part = -1;
  ASSERT_TRUE(coll->GetNestedElement(5)->GetScalarAttribute("timestep", t));
  ASSERT_TRUE(coll->GetNestedElement(5)->GetScalarAttribute("part", part));
  EXPECT_EQ(t, 3.0);
  EXPECT_EQ(part, 1);
  EXPECT_STREQ(coll->GetNestedElement(5)->GetAttribute("file"), "vtk/contacts_000002.vtp");
  root->Delete();
  const auto frames = read_series(dir.string());
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[1].index, 1);
  EXPECT_EQ(frames[1].time, 2.0);
  EXPECT_EQ(frames[1].grains, "vtk/grains_000001.vtu");
  EXPECT_TRUE(fs::exists(dir / "grains.pvd"));
  EXPECT_TRUE(fs::exists(dir / "contacts.pvd"));
  // Checkpoint round trip keeps the frame list.
  struct MemArchive : Archive {
    std::map<std::string, std::vector<double>> m;
    void put(const std::string& n, const std::vector<double>& v) override { m[n] = v; }
    std::vector<double> get(const std::string& n) const override { return m.at(n); }
    bool has(const std::string& n) const override { return m.count(n) > 0; }
  } ar;
  obs.save(ar);
  VtkOutputObserver again(dir.string(), o);
  again.load(ar);
  ASSERT_EQ(again.frames().size(), 3u);
  EXPECT_EQ(again.frames()[2].time, 3.0);
  EXPECT_EQ(again.frames()[2].contacts, "vtk/contacts_000002.vtp");
  fs::remove_all(dir);
}

// A tiny chute run twice through the program, with and without VTK output and pictures: same
// final state.
TEST(VtkOutput, WritingDoesNotChangeTheTrajectory) {
  const fs::path dir = fresh_dir("trajectory");
  {
    std::ofstream f(dir / "tiny.toml");
    f << "seed = 3\n[box]\nlx = 6.0\nly = 6.0\nh = 3.0\n[contact]\nk_n = 5.6e3\n[time]\nn_c = 20\n"
         "[base]\npack_height = 5.0\ndepth = 2.0\ncache_dir = \""
      << (dir / "cache").string()
      << "\"\n[flow]\ntheta_deg = 26.0\n[protocol]\nerase_duration = 1.0\nrelax_duration = 1.0\n"
         "measure_duration = 1.0\n";
  }
  auto run = [&](const std::string& out, const std::string& extra) {
    const std::string cmd = std::string(test_paths::binary) + " run " + (dir / "tiny.toml").string() + " -q -j 1 --out " +
                            (dir / out).string() + " " + extra + " > /dev/null 2>&1";
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(run("plain", ""), 0);
  // ParaView files and pictures both on: neither may change the trajectory.
  ASSERT_EQ(run("vtk", "--set output.vtk_interval=0.25 --set output.snapshot_interval=1.0 "
                       "--set output.snapshot_width=64 --set output.snapshot_height=48"),
            0);
  EXPECT_TRUE(fs::exists(dir / "vtk/images/sliding_000000.png"));
  // One frame at every multiple of the interval (in steps) up to the last step.
  nlohmann::json sum;
  std::ifstream(dir / "vtk/summary.json") >> sum;
  const std::int64_t every = sum["vtk_output"]["interval_steps"], steps = sum["steps"];
  EXPECT_EQ(std::int64_t(read_series((dir / "vtk").string()).size()), steps / every);
  EXPECT_EQ(sum["vtk_output"]["frames"], steps / every);
  const EngineState a = read_state((dir / "plain/final_state.h5").string());
  const EngineState b = read_state((dir / "vtk/final_state.h5").string());
  ASSERT_EQ(a.grains.size(), b.grains.size());
  EXPECT_EQ(a.step, b.step);
  for (std::size_t k = 0; k < a.grains.size(); ++k) {
    ASSERT_EQ(a.grains.id[k], b.grains.id[k]);
    for (int d = 0; d < 3; ++d) {
      ASSERT_EQ(a.grains.x[k][d], b.grains.x[k][d]) << "grain " << k;
      ASSERT_EQ(a.grains.v[k][d], b.grains.v[k][d]) << "grain " << k;
      ASSERT_EQ(a.grains.w[k][d], b.grains.w[k][d]) << "grain " << k;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace chute
