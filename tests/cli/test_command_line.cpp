// One vocabulary across the commands (issue 18): unknown commands and options named with a
// did-you-mean, `help CMD`, -j/--threads 1..1024 and -J/--jobs everywhere, integer ranges as
// integers, the old spellings mapped or refused. Every refusal is exit code 2 with nothing on
// disk changed.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "run_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;
using namespace testing_util;


TEST(CommandLine, UnknownCommandIsNamedWithASuggestion) {
  std::string out;
  EXPECT_EQ(run_cli({"frobnicate"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "error: unknown command 'frobnicate'")) << out;
  EXPECT_FALSE(has(out, "A subcommand is required")) << out;
  EXPECT_EQ(run_cli({"rnu", "x.toml"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "unknown command 'rnu'; did you mean 'run'?")) << out;
  EXPECT_EQ(run_cli({"chek"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "did you mean 'check'?")) << out;
  EXPECT_EQ(run_cli({}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "error: a command is required")) << out;
}

TEST(CommandLine, UnknownOptionIsNamedWithASuggestionAndNothingRuns) {
  const std::string dir = fresh_dir("cl-flag");
  write_file(dir + "/s.toml", tiny_scene());
  const auto before = listing(dir);
  std::string out;
  EXPECT_EQ(run_cli({"run", dir + "/s.toml", "-o", dir + "/run", "--forse"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "error: chutelab run: unknown option '--forse'; did you mean '--force'?")) << out;
  EXPECT_EQ(run_cli({"run", dir + "/s.toml", "--bogus"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "unknown option '--bogus'")) << out;
  EXPECT_EQ(run_cli({"check", dir + "/s.toml", "--thread=2"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "unknown option '--thread'; did you mean '--threads'?")) << out;
  EXPECT_EQ(listing(dir), before);
  fs::remove_all(dir);
}

TEST(CommandLine, HelpCommandPrintsThatCommandsOptions) {
  std::string out;
  EXPECT_EQ(run_cli({"help", "run"}, &out, {}, 30), 0);
  EXPECT_TRUE(has(out, "--threads")) << out;
  EXPECT_TRUE(has(out, "--resume")) << out;
  EXPECT_TRUE(has(out, "Run a scene")) << out;
  std::string direct;
  EXPECT_EQ(run_cli({"run", "--help"}, &direct, {}, 30), 0);
  EXPECT_EQ(out, direct);
  EXPECT_EQ(run_cli({"help"}, &out, {}, 30), 0);
  EXPECT_TRUE(has(out, "sweep")) << out;
  EXPECT_EQ(run_cli({"help", "rendr"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "unknown command 'rendr'; did you mean 'render'?")) << out;
}

// -j means threads in every command, from 1 to 1024, the range printed as integers.
TEST(CommandLine, ThreadsAreOneTo1024Everywhere) {
  const std::string dir = fresh_dir("cl-threads");
  write_file(dir + "/s.toml", tiny_scene());
  const std::string s = dir + "/s.toml";
  const std::vector<std::vector<std::string>> cmds = {
      {"run", s}, {"check", s}, {"live", s}, {"serve", s}, {"demo-probe", s}, {"convert", s, dir + "/x.data"},
      {"sweep", s}, {"tradeoff", s}};
  for (const auto& base : cmds)
    for (const char* bad : {"0", "1025", "2.5"}) {
      auto args = base;
      args.insert(args.end(), {"-j", bad});
      std::string out;
      EXPECT_EQ(run_cli(args, &out, {}, 30), 2) << base[0] << " -j " << bad << ": " << out;
      EXPECT_TRUE(has(out, "allowed: an integer in [1, 1024]")) << base[0] << ": " << out;
      EXPECT_TRUE(has(out, "--threads")) << base[0] << ": " << out;
    }
  EXPECT_EQ(listing(dir), std::vector<std::string>{s});
  fs::remove_all(dir);
}

TEST(CommandLine, JobsAreCapitalJWhereSeveralRunsGoAtOnce) {
  const std::string dir = fresh_dir("cl-jobs");
  write_file(dir + "/s.toml", tiny_scene());
  for (const auto& base : std::vector<std::vector<std::string>>{
           {"sweep", dir + "/s.toml"}, {"tradeoff", dir + "/s.toml"}, {"demo"}, {"reproduce"}}) {
    auto args = base;
    args.insert(args.end(), {"-J", "0", "-o", dir + "/out"});
    std::string out;
    EXPECT_EQ(run_cli(args, &out, {}, 30), 2) << base[0] << ": " << out;
    EXPECT_TRUE(has(out, "--jobs")) << base[0] << ": " << out;
    EXPECT_TRUE(has(out, "allowed: an integer in [1, 1024]")) << base[0] << ": " << out;
  }
  // The demo's old -p still parses, with a warning naming the new word.
  std::string out;
  EXPECT_EQ(run_cli({"demo", "-p", "2", "--progress-interval", "-1", "-o", dir + "/out"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "-J/--jobs")) << out;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  fs::remove_all(dir);
}

TEST(CommandLine, OldWordsAreMappedOrRefusedClearly) {
  std::string out;
  // render --step was a frame index: refused, naming --frame.
  EXPECT_EQ(run_cli({"render", "/nonexistent-run", "--step", "3"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "render --step is now --frame")) << out;
  // sweep --force meant "rerun": still parsed, with a warning naming --rerun.
  const std::string dir = fresh_dir("cl-old");
  write_file(dir + "/sw.toml", "this is not toml [");
  EXPECT_EQ(run_cli({"sweep", dir + "/sw.toml", "--force", "--dry-run"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "--force is now --rerun")) << out;
  EXPECT_EQ(run_cli({"sweep", dir + "/sw.toml", "--threads-per-run", "1", "--dry-run"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "-j/--threads")) << out;
  fs::remove_all(dir);
}

TEST(CommandLine, IntegerRangesPrintAsIntegers) {
  const std::string dir = fresh_dir("cl-int");
  write_file(dir + "/s.toml", tiny_scene());
  std::string out;
  EXPECT_EQ(run_cli({"check", dir + "/s.toml", "--set", "seed=-1"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "an integer in [0, 2147483647]")) << out;
  EXPECT_FALSE(has(out, "e+09")) << out;
  EXPECT_EQ(run_cli({"bench-render", "--frames", "0"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "allowed: an integer in [1, 1000]")) << out;
  EXPECT_EQ(run_cli({"render", dir, "--fps", "1000"}, &out, {}, 30), 2);
  EXPECT_TRUE(has(out, "allowed: a number in [0.1, 240]")) << out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace chute
