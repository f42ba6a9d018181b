// Subcommand keys: every scene key with unit, default, range and meaning (docs/scenes.md).
#include <cstdio>
#include <sstream>

#include "cli/commands.hpp"
#include "io/scene_schema.hpp"

namespace chute {

static std::string range_text(const KeySpec& k) {
  std::ostringstream o;
  o.precision(10);
  if (k.type == KeyType::Number || k.type == KeyType::Integer) {
    o << (k.min_open ? "(" : "[") << k.min << ", " << k.max << "]";
  } else if (!k.choices.empty()) {
    for (std::size_t i = 0; i < k.choices.size(); ++i) o << (i ? ", " : "") << '"' << k.choices[i] << '"';
  } else {
    o << type_name(k.type);
  }
  return o.str();
}

void add_keys_command(CLI::App& app) {
  auto* keys = app.add_subcommand("keys", "List every scene key (Markdown table)");
  keys->callback([] {
    std::printf("| key | type | default | unit | allowed | meaning |\n|---|---|---|---|---|---|\n");
    for (const auto& k : scene_schema())
      std::printf("| `%s` | %s | `%s` | %s | %s | %s |\n", k.path.c_str(), type_name(k.type).c_str(),
                  k.def.c_str(), k.unit.c_str(), range_text(k).c_str(), k.doc.c_str());
    std::exit(0);
  });
}

}  // namespace chute
