#pragma once
// ChuteLab state files (.h5): grains, the full pair list with tangential history and sliding
// flags, forces, and the clock. Enough to continue a run bit for bit. Layout: docs/formats.md.
#include <string>

#include "engine/engine.hpp"

namespace chute {

class H5File;

inline constexpr std::int64_t kStateFormatVersion = 1;

// The chute around a state: the engine's state holds gravity as a vector, the file the
// inclination it is tilted by (chute/incline.hpp), which read_state turns back into that vector.
struct StateMeta {
  Box box;
  double theta_deg = 0.0;  // the chute's inclination
  double z_base = 0.0;  // base surface height (profiles' z = 0)
  std::string scene_toml;  // the resolved scene that produced the state ("" if none)
};

void write_state(const std::string& path, const EngineState& s, const StateMeta& meta);
// Throws H5Error / std::runtime_error with a clear message for anything inconsistent.
EngineState read_state(const std::string& path, StateMeta* meta = nullptr);
// The same into / from an open file (checkpoints add their own groups next to the state).
void write_state(H5File& f, const EngineState& s, const StateMeta& meta);
EngineState read_state(const H5File& f, const std::string& label, StateMeta* meta = nullptr);

// Only the fixed grains of a state (the cached base).
void write_grains(const std::string& path, const Grains& g, const Box& box, double z_top);
Grains read_grains(const std::string& path, Box* box = nullptr, double* z_top = nullptr);

}  // namespace chute
