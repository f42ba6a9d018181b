// The run table behind `chutelab compare`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "measure/run_table.hpp"
#include "measure_fixtures.hpp"

namespace chute {
namespace {

nlohmann::json summary(double theta, double mu, const char* regime, double phi, double chi, double zc) {
  return {{"scene", "s"},
          {"theta_deg", theta},
          {"mu", mu},
          {"k_n", 5.6e4},
          {"H_nominal", 20.0},
          {"regime", regime},
          {"averages", {{"phi", phi}, {"vx", 3.0}, {"T", 0.2}, {"Zc", zc}, {"chi", chi}, {"zeta", chi * zc}}},
          {"bagnold", {{"A", 0.11}, {"r2", nullptr}}}};
}

TEST(RunTable, ReadsParametersAndAveragesFromSummaries) {
  const std::vector<std::pair<std::string, nlohmann::json>> runs = {
      {"a", summary(24, 0.5, "steady", 0.58, 0.3, 2.0)},
      {"b", summary(27.5, 0.3, "accelerating", 0.56, 0.45, 1.5)}};
  const RunTable t = build_run_table(runs);
  ASSERT_EQ(t.cells.size(), 2u);
  EXPECT_EQ(t.cells[0][t.column("run")], "a");
  EXPECT_EQ(t.cells[1][t.column("regime")], "accelerating");
  EXPECT_DOUBLE_EQ(t.values[1][t.column("theta_deg")], 27.5);
  EXPECT_DOUBLE_EQ(t.values[0][t.column("zeta")], 0.6);
  EXPECT_DOUBLE_EQ(t.values[1][t.column("bagnold_A")], 0.11);
  // Missing and null entries are empty cells / NaN values.
  EXPECT_EQ(t.cells[0][t.column("bagnold_r2")], "");
  EXPECT_TRUE(std::isnan(t.values[0][t.column("mu_eff")]));
  const std::string csv = run_table_csv(t);
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("run,scene,regime,theta_deg,mu"), 0u);
  EXPECT_NE(csv.find("\nb,s,accelerating,27.5,0.3,56000,"), std::string::npos);
  const std::string text = run_table_text(t);
  EXPECT_NE(text.find("accelerating"), std::string::npos);
  EXPECT_EQ(text.find("phi_err"), std::string::npos);  // brief columns only
}

TEST(RunTable, PrintsAMeasuredValueToThePrecisionItsErrorSupports) {
  nlohmann::json s = summary(24, 0.5, "steady", 0.583421, 0.3, 2.0);
  s["averages_err"] = {{"phi", 0.0042}, {"vx", 0.21}};
  s["averages"]["vx"] = 3.0512;
  s["H_measured"] = 19.87654321;  // no error column: six digits
  const RunTable t = build_run_table(std::vector<std::pair<std::string, nlohmann::json>>{{"a", s}});
  const std::string text = run_table_text(t, true);
  EXPECT_NE(text.find("0.5834 "), std::string::npos) << text;
  EXPECT_NE(text.find("0.0042 "), std::string::npos) << text;
  EXPECT_NE(text.find("3.05 "), std::string::npos) << text;
  EXPECT_EQ(text.find("3.0512"), std::string::npos) << text;
  EXPECT_NE(text.find("19.8765"), std::string::npos) << text;
  EXPECT_NE(run_table_csv(t).find(",0.583421,0.0042,3.0512,0.21,"), std::string::npos);  // the csv: every digit
}

TEST(RunTable, CompareCommandWritesCsvAndRefusesNonRuns) {
  const std::string dir = testing::temp_dir("compare");
  for (const char* r : {"r1", "r2"}) {
    std::filesystem::create_directories(dir + "/" + r);
    std::ofstream(dir + "/" + r + "/summary.json") << summary(24, 0.5, "steady", 0.58, 0.3, 2.0).dump();
  }
  ASSERT_EQ(testing::run_chutelab("compare " + dir + "/r1 " + dir + "/r2 --csv " + dir + "/t.csv"), 0);
  std::ifstream f(dir + "/t.csv");
  std::string head, l1, l2, l3;
  std::getline(f, head);
  std::getline(f, l1);
  std::getline(f, l2);
  EXPECT_EQ(l1.substr(0, 3), "r1,");
  EXPECT_EQ(l2.substr(0, 3), "r2,");
  EXPECT_FALSE(std::getline(f, l3));
  EXPECT_EQ(testing::run_chutelab("compare " + dir + "/r1 " + dir + "/none"), 2);
  std::filesystem::create_directories(dir + "/bad");
  std::ofstream(dir + "/bad/summary.json") << "{ not json";
  EXPECT_EQ(testing::run_chutelab("compare " + dir + "/bad"), 2);
  EXPECT_THROW(build_run_table(std::vector<std::string>{dir + "/none"}), RunTableError);
}

}  // namespace
}  // namespace chute
