// Caches keyed by a hash with a defined value, the full key stored beside the file and compared
// (issue 18): a rebuilt binary finds its bases again, and two recipes are never confused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "model/stable_hash.hpp"
#include "run/install_paths.hpp"
#include "run_util.hpp"

namespace chute {
namespace {

namespace fs = std::filesystem;
using namespace testing_util;

TEST(StableHash, HasFnv1aDefinedValues) {  // (the published FNV-1a 64-bit test vectors)
  EXPECT_EQ(fnv1a64_hex(""), "cbf29ce484222325");
  EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(fnv1a64_hex("foobar"), "85944171f73967e8");
}

std::string base_source(const std::string& run) {
  std::ifstream f(run + "/summary.json");
  return nlohmann::json::parse(f).value("base_source", std::string());
}

TEST(BaseCache, NamedByTheRecipesHashAndReusedOnlyWhenItsStoredKeyMatches) {
  const std::string dir = fresh_dir("base-cache");
  const std::string cache = dir + "/cache";
  write_file(dir + "/s.toml", testing::tiny_chute(3.0, "[base]\ncache_dir = \"" + cache +
                                                           "\"\n[protocol]\nerase_duration = 0.2\nrelax_duration = "
                                                           "0.2\nmeasure_duration = 0.2\n[output]\nplots = false"));
  auto run = [&](const std::string& out) {
    std::string log;
    EXPECT_EQ(run_cli({"run", dir + "/s.toml", "-o", dir + "/" + out, "-j", "1", "-q"}, &log), 0) << log;
    return base_source(dir + "/" + out);
  };
  EXPECT_EQ(run("a").rfind("cache:", 0), std::string::npos);  // poured
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cache)) files.push_back(e.path().filename());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 2u);
  const std::string name = files[0].string();  // base-<16 hex digits>.h5, and its .key
  ASSERT_EQ(name.size(), 5 + 16 + 3) << name;
  EXPECT_EQ(files[1].string(), name + ".key");
  const std::string key = read_file(cache + "/" + name + ".key");
  EXPECT_EQ(name, "base-" + fnv1a64_hex(key) + ".h5");  // the name is the hash of the stored recipe
  // The kernels' build is in the recipe: a package's portable and x86-64-v4 builds pour bases
  // that differ in their last bits, and never take each other's.
  EXPECT_EQ(key.rfind("v1 " + kernel_build() + " ", 0), 0u) << key;
  EXPECT_EQ(run("b"), "cache:" + cache + "/" + name);   // found again
  // A file under that name whose stored key is another recipe (a hash collision, or a cache
  // written by a differing recipe) is never taken for this one: the base is poured again.
  write_file(cache + "/" + name + ".key", key + " other");
  EXPECT_EQ(run("c").rfind("cache:", 0), std::string::npos);
  EXPECT_EQ(read_file(cache + "/" + name + ".key"), key);
  EXPECT_EQ(run("d"), "cache:" + cache + "/" + name);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace chute
