// libFuzzer target: the scene parser and validator (and the scene -> configuration step).
// Input: a TOML scene, optionally followed by a line "--" and --set overrides, one per line.
// Any outcome but a valid scene or a SceneError is a bug (a crash, another exception, a
// resolved scene that does not parse back to itself).
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

#include "run/configure.hpp"
#include "io/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  if (const auto cut = text.find("\n--\n"); cut != std::string::npos) {
    std::string rest = text.substr(cut + 4);
    text.resize(cut);
    for (std::size_t p = 0; p <= rest.size();) {
      const auto nl = rest.find('\n', p);
      const std::string line = rest.substr(p, nl == std::string::npos ? std::string::npos : nl - p);
      if (!line.empty()) sets.push_back(line);
      if (nl == std::string::npos) break;
      p = nl + 1;
    }
  }
  try {
    const chute::Scene s = chute::Scene::from_string(text, sets, "fuzz");
    const std::string resolved = s.resolved_toml();
    // A run folder's scene.toml and a checkpoint's scene must read back as the same scene.
    const chute::Scene back = chute::Scene::from_resolved(resolved);
    if (back.resolved_toml() != resolved) {
      std::fprintf(stderr, "resolved scene does not round-trip:\n%s\n---\n%s\n", resolved.c_str(),
                   back.resolved_toml().c_str());
      std::abort();
    }
    (void)chute::chute_config(s);
  } catch (const chute::SceneError&) {
  }
  return 0;
}
