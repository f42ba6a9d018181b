#pragma once
// LAMMPS data files (atom_style sphere), so LAMMPS and LIGGGHTS start from exactly ChuteLab's
// grains and back. Format: docs/performance.md ("Converting states").
//
// Atom types: type 1 = flowing grain, type 2 = frozen base grain (`fix freeze`). On reading, the
// types listed in LammpsTypes::frozen are frozen and every other type flows. Atom ids 1..N are
// ChuteLab ids 0..N-1 (any distinct positive ids are accepted on reading; they are ranked).
// Velocities carry the angular velocity (wx wy wz), as atom_style sphere writes them.
#include <set>
#include <stdexcept>
#include <string>

#include "engine/box.hpp"
#include "engine/grains.hpp"

namespace chute {

struct LammpsDataError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct LammpsTypes {
  std::set<int> frozen = {2};
};

struct LammpsData {
  Grains grains;   // ordered by atom id; fixed grains have zero velocity
  Box box;         // lx = xhi - xlo, ly = yhi - ylo; positions shifted so the box starts at 0
  double zlo = 0, zhi = 0;
  std::string title;  // first line of the file
};

// Largest atom count accepted (checked before anything is allocated).
inline constexpr long long kMaxDataAtoms = 1LL << 28;

// Throws LammpsDataError naming the file, the line and what is wrong.
LammpsData read_lammps_data(const std::string& path, const LammpsTypes& types = {});

// Writes N atoms, 2 atom types, the box [0, lx) x [0, ly) x [zlo, zhi] (z range: the grains
// plus one diameter of margin), Atoms # sphere with image flags, Velocities. Full precision.
void write_lammps_data(const std::string& path, const Grains& g, const Box& box,
                       const std::string& title);

// True when the file starts with the HDF5 signature (a ChuteLab .h5 file), false otherwise.
bool is_hdf5_file(const std::string& path);

}  // namespace chute
