// The README's "Using it" and every command's --help agree (issue 18): each example line names a
// command and options that command has, and each word of the vocabulary table exists in every
// command the table says has it.
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_util.hpp"
#include "test_paths.hpp"

namespace chute {
namespace {

using namespace testing_util;

std::string using_it_section() {
  const std::string readme = read_file(std::string(test_paths::source_dir) + "/README.md");
  const auto a = readme.find("## Using it");
  const auto b = readme.find("\n## ", a + 1);
  return a == std::string::npos ? "" : readme.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

// The options of `chutelab help CMD` ("-j,--threads" -> -j, --threads); empty when CMD is not a command.
std::set<std::string> options_of(const std::string& cmd) {
  std::string out;
  if (run_cli({"help", cmd}, &out, {}, 30) != 0) return {};
  std::set<std::string> o;
  const std::regex opt("(^|[\\s,])(--?[A-Za-z][A-Za-z0-9-]*)");
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  -", 0) != 0) continue;  // option lines only, not the descriptions
    const std::string names = line.substr(0, line.find_first_of(" ", 2));
    for (std::sregex_iterator m(names.begin(), names.end(), opt), e; m != e; ++m) o.insert((*m)[2]);
  }
  o.insert("--help");
  return o;
}

TEST(Readme, UsingItExamplesUseOnlyOptionsTheirCommandsHave) {
  const std::string sec = using_it_section();
  ASSERT_FALSE(sec.empty());
  std::istringstream in(sec);
  int lines = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("build/chutelab ", 0) != 0) continue;
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string exe, cmd;
    words >> exe >> cmd;
    const auto opts = options_of(cmd);
    ASSERT_FALSE(opts.empty()) << "README: '" << cmd << "' is not a command: " << line;
    for (std::string w; words >> w;)
      if (w.rfind("-", 0) == 0 && w != "-") {
        w = w.substr(0, w.find('='));
        EXPECT_TRUE(opts.count(w)) << "README: chutelab " << cmd << " has no " << w << ": " << line;
      }
    ++lines;
  }
  EXPECT_GE(lines, 10);
}

TEST(Readme, VocabularyTableHoldsForTheCommandsItNames) {
  const std::string sec = using_it_section();
  std::istringstream in(sec);
  int rows = 0;
  std::map<std::string, std::set<std::string>> known;  // command -> its options (empty: not a command)
  const std::regex tick("`([^`]+)`");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `-", 0) != 0) continue;  // a row of the option table
    const auto bar = line.find('|', 2);
    const std::string head = line.substr(0, bar), meaning = line.substr(bar);
    std::vector<std::string> words;  // the row's spellings: -j, --threads
    for (std::sregex_iterator m(head.begin(), head.end(), tick), e; m != e; ++m)
      words.push_back((*m)[1].str().substr(0, (*m)[1].str().find(' ')));
    // Every command the row's text names (in backticks or not: "sweep: cores ÷ runs at once").
    int commands = 0;
    const std::regex word("[a-z][a-z-]*[a-z]");
    std::set<std::string> seen;
    for (std::sregex_iterator m(meaning.begin(), meaning.end(), word), e; m != e; ++m) {
      const std::string cmd = (*m)[0].str();
      if (!seen.insert(cmd).second) continue;
      if (!known.count(cmd)) known[cmd] = options_of(cmd);
      const auto& opts = known[cmd];
      if (opts.empty()) continue;  // not a command's name
      ++commands;
      for (const auto& w : words) EXPECT_TRUE(opts.count(w)) << cmd << " lacks " << w << " (README: " << line << ")";
    }
    if (words.front() == "-j" || words.front() == "-J" || words.front() == "--resume" || words.front() == "--rerun") {
      EXPECT_GT(commands, 0) << "the row names no command: " << line;
    }
    ++rows;
  }
  EXPECT_GE(rows, 7);
}

}  // namespace
}  // namespace chute
