// `chutelab serve` in a real browser: Debian's headless chromium, driven through the DevTools
// protocol by tests/browser/drive_page.py (python3-websocket), moves the μ slider, pauses and
// checks a screenshot; then the lesson's log holds the page's commands. The same for the page of
// `serve --panels`: three pictures, the μ of panel 2 alone moved, every panel paused. Skipped, with a
// message, where chromium or python3-websocket is not installed (scripts/setup.sh installs both).
#include "test_paths.hpp"
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "measure_fixtures.hpp"

namespace fs = std::filesystem;
using namespace chute::testing;

namespace {
bool have(const std::string& shell_test) { return std::system((shell_test + " > /dev/null 2>&1").c_str()) == 0; }

std::string slurp(const fs::path& p) {
  std::stringstream s;
  s << std::ifstream(p).rdbuf();
  return s.str();
}

// `chutelab serve ARGS` on a tiny chute, reading commands from a fifo like a terminal, driven
// by drive_page.py DRIVE_ARGS; returns the lesson folder (the commands.log there) after quit.
std::string serve_and_drive(const std::string& tag, const std::string& serve_args, const std::string& drive_args,
                            std::string* screenshot) {
  const std::string d = temp_dir(tag);
  const std::string scene = write_scene(d, "tiny", tiny_chute(4.0, "[flow]\ntheta_deg = 27.0\n"));
  const fs::path fifo = fs::path(d) / "stdin";
  fs::remove(fifo);
  EXPECT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // The server reads commands from the fifo (kept open below), like a terminal.
  const std::string cmd = std::string(test_paths::binary) + " serve " + scene + " --port 0 -j 1 --settle 0.5 " +
                          "--frame-interval 0.25 " + serve_args + " --out " + d + "/lesson < " + fifo.string() +
                          " > " + d + "/out.txt 2> " + d + "/err.txt";
  std::thread server([cmd, d] {
    const int rc = std::system(cmd.c_str());
    std::ofstream(d + "/rc") << (WIFEXITED(rc) ? WEXITSTATUS(rc) : -1);
  });
  std::ofstream keyboard(fifo);  // opens once the server reads its end
  // However the test ends, the server is told to quit and waited for.
  struct Quit {
    std::ofstream& keyboard;
    std::thread& server;
    ~Quit() {
      if (keyboard.is_open()) {
        keyboard << "quit" << std::endl;
        keyboard.close();
      }
      if (server.joinable()) server.join();
    }
  } quit_at_end{keyboard, server};
  std::string url;
  const std::regex open_line("open (http://\\S+)");
  for (int k = 0; k < 600 && url.empty(); ++k) {
    std::smatch m;
    const std::string out = slurp(d + "/out.txt");
    if (std::regex_search(out, m, open_line)) url = m[1];
    else std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  EXPECT_FALSE(url.empty()) << "serve printed no URL: " << slurp(d + "/out.txt") << slurp(d + "/err.txt");
  if (url.empty()) return d + "/lesson";
  EXPECT_NE(url.find("http://127.0.0.1:"), std::string::npos) << "bound to the loopback by default: " << url;
  *screenshot = d + "/screenshot.png";
  const std::string drive = "/usr/bin/python3 " + std::string(test_paths::source_dir) + "/tests/browser/drive_page.py " +
                            url + " " + *screenshot + " " + drive_args + " > " + d + "/drive.txt 2>&1";
  const int rc = std::system(drive.c_str());
  keyboard << "quit" << std::endl;
  keyboard.close();
  server.join();
  const std::string log = slurp(d + "/drive.txt");
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << log;
  EXPECT_NE(log.find("PASS"), std::string::npos) << log;
  EXPECT_EQ(slurp(d + "/rc"), "0") << slurp(d + "/err.txt");
  return d + "/lesson";
}

bool no_browser() { return !have("command -v chromium") || !have("/usr/bin/python3 -c 'import websocket'"); }
const char* kNoBrowser =
    "chromium or python3-websocket is not installed: the browser test of `chutelab serve` is skipped "
    "(scripts/setup.sh installs both)";

void keep_screenshot(const char* env, const std::string& shot) {
  if (const char* keep = std::getenv(env)) fs::copy_file(shot, keep, fs::copy_options::overwrite_existing);
}
}  // namespace

TEST(ServeBrowser, SliderPauseAndScreenshotInHeadlessChromium) {
  if (no_browser()) GTEST_SKIP() << kNoBrowser;
  std::string shot;
  const std::string lesson = serve_and_drive("serve-browser", "", "", &shot);
  ASSERT_FALSE(shot.empty());
  EXPECT_GT(fs::file_size(shot), 20000u);
  // The page's commands went through the lesson's log like the terminal's, so they replay.
  const std::string commands = slurp(lesson + "/commands.log");
  for (const char* c : {"set mu 0.8", "pause", "resume", "quit"}) EXPECT_NE(commands.find(c), std::string::npos) << commands;
  keep_screenshot("CHUTELAB_KEEP_SCREENSHOT", shot);
}

TEST(ServeBrowser, PanelsPageShowsEveryPanelAndSteersOne) {
  if (no_browser()) GTEST_SKIP() << kNoBrowser;
  std::string shot;
  const std::string lesson = serve_and_drive("serve-panels", "--panels --panel-mu 0.3,0.5,1", "--panels 3", &shot);
  ASSERT_FALSE(shot.empty());
  EXPECT_GT(fs::file_size(shot), 40000u);
  // The lesson's log has the page's command for panel 2 and the lesson-wide pause; panel 2's
  // own log has the change, panel 1's has not.
  const std::string commands = slurp(lesson + "/commands.log");
  EXPECT_NE(commands.find("panel 2 set mu 0.8"), std::string::npos) << commands;
  EXPECT_NE(commands.find("pause"), std::string::npos) << commands;
  EXPECT_NE(slurp(lesson + "/mu_0.5/commands.log").find("set mu 0.8"), std::string::npos);
  EXPECT_EQ(slurp(lesson + "/mu_0.3/commands.log").find("set mu"), std::string::npos);
  const auto panels = read_json(lesson + "/panels.json");
  ASSERT_EQ(panels["panels"].size(), 3u);
  EXPECT_DOUBLE_EQ(panels["panels"][1]["mu"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(panels["panels"][2]["mu"].get<double>(), 1.0);
  keep_screenshot("CHUTELAB_KEEP_PANELS_SCREENSHOT", shot);
}
