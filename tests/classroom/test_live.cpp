// Live mode: command parsing, and the real binary steered through its standard input.
#include "test_paths.hpp"
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "classroom/live_session.hpp"

namespace fs = std::filesystem;
using namespace chute;

TEST(LiveCommands, ParseValidAndRejectBad) {
  std::string err;
  auto c = parse_live_command("set mu 0.8", &err);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, LiveCommand::SetMu);
  EXPECT_DOUBLE_EQ(c->value, 0.8);
  c = parse_live_command("set theta 26", &err);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, LiveCommand::SetTheta);
  c = parse_live_command("color coordination", &err);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->text, "coordination");
  for (const char* w : {"snapshot", "pause", "resume", "quit", "help"}) EXPECT_TRUE(parse_live_command(w, &err)) << w;
  for (const char* bad : {"set mu", "set mu x", "set mu -1", "set theta 95", "set e_n 2", "set k_n 5", "color red",
                          "pause now", "jump", "set mu 0.5 0.6", "set mu nan"}) {
    err.clear();
    EXPECT_FALSE(parse_live_command(bad, &err)) << bad;
    EXPECT_FALSE(err.empty()) << bad;
    EXPECT_EQ(err.find('\n'), std::string::npos) << "one line: " << bad;
  }
}

TEST(LiveMode, SteeredThroughStandardInput) {
  const fs::path d = fs::temp_directory_path() / ("chutelab-live-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "tiny.toml") << "seed = 2\n[box]\nlx = 6.0\nly = 6.0\nh = 3.0\n[contact]\nk_n = 5.6e3\nmu = 0.3\n"
                                    "[time]\nn_c = 20\n[base]\npack_height = 5.0\ncache_dir = \"" +
                                        (d / "cache").string() + "\"\n[flow]\ntheta_deg = 26.0\n";
  std::ofstream(d / "commands.txt") << "set mu 0.8\nfly away\nset theta 27\npause\ncolor velocity\nresume\nsnapshot\nhelp\nquit\n";
  const std::string cmd = std::string(test_paths::binary) + " live " + (d / "tiny.toml").string() + " --out " +
                          (d / "live").string() + " -j 1 --settle 0.5 --frame-interval 0.2 < " +
                          (d / "commands.txt").string() + " > " + (d / "out.txt").string() + " 2> " +
                          (d / "err.txt").string();
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  std::stringstream err, out, log;
  err << std::ifstream(d / "err.txt").rdbuf();
  out << std::ifstream(d / "out.txt").rdbuf();
  log << std::ifstream(d / "live" / "commands.log").rdbuf();
  // The bad command got a one-line error and the run went on.
  EXPECT_NE(err.str().find("unknown command 'fly'"), std::string::npos) << err.str();
  EXPECT_NE(out.str().find("mu = 0.8"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("theta = 27"), std::string::npos);
  // Changes are visible in live.json, and every good command is logged with its time.
  const auto j = nlohmann::json::parse(std::ifstream(d / "live" / "live.json"));
  EXPECT_DOUBLE_EQ(j["mu"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(j["theta_deg"].get<double>(), 27.0);
  EXPECT_TRUE(j["averages"].contains("chi"));
  EXPECT_NE(log.str().find("set mu 0.8"), std::string::npos);
  EXPECT_EQ(log.str().find("fly"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "live" / "live.html"));
  // Frames were written (atomically: no temporary file left), and the snapshot command's picture.
  EXPECT_GT(fs::file_size(d / "live" / "live.png"), 1000u);
  EXPECT_FALSE(fs::exists(d / "live" / "live.png.tmp.png"));
  EXPECT_GT(fs::file_size(d / "live" / "snapshot_1.png"), 1000u);
  EXPECT_EQ(j["color"].get<std::string>(), "velocity");
  EXPECT_FALSE(j["paused"].get<bool>());
  for (const char* c : {"pause", "color velocity", "resume", "snapshot", "quit"})
    EXPECT_NE(log.str().find(c), std::string::npos) << c;
  EXPECT_NE(out.str().find("paused"), std::string::npos);
  // Replaying the log reproduces the same parameter changes.
  const std::string rep = std::string(test_paths::binary) + " live " + (d / "tiny.toml").string() + " --out " +
                          (d / "replay").string() + " -j 1 --settle 0.5 --frame-interval 0.2 --duration 1 --replay " +
                          (d / "live" / "commands.log").string() + " < /dev/null > /dev/null 2>&1";
  EXPECT_EQ(std::system(rep.c_str()), 0);
  const auto r = nlohmann::json::parse(std::ifstream(d / "replay" / "live.json"));
  EXPECT_DOUBLE_EQ(r["mu"].get<double>(), 0.8);
  fs::remove_all(d);
}
