#pragma once
// Where the files that ship with ChuteLab are: next to the executable's source tree, or installed
// under share/chutelab, or else the source tree the binary was built from.
#include <string>

namespace chute {

// Folder of the ready scenes (scenes/).
std::string scenes_dir();
// Folder of the benchmark's LAMMPS/LIGGGHTS input templates (bench/).
std::string bench_dir();
// The source tree this binary was built from (its scripts/ hold the reproduction's checks).
std::string source_dir();

}  // namespace chute
