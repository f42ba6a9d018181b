#pragma once
// Where the files that ship with ChuteLab are: next to the executable's source tree, or installed
// under share/chutelab, or else the source tree the binary was built from. And which build of
// the kernels runs: a portable package carries a second copy of the program built for x86-64-v4
// (AVX-512), which takes over at start on a CPU that has it (start_kernel_build).
#include <string>

namespace chute {

// Folder of the ready scenes (scenes/).
std::string scenes_dir();
// Folder of the benchmark's LAMMPS/LIGGGHTS input templates (bench/).
std::string bench_dir();
// The source tree this binary was built from (its scripts/ hold the reproduction's checks).
std::string source_dir();

// The instruction set this binary's kernels were compiled for: "native" (-march=native),
// "x86-64" (the portable baseline: SSE2 packs of 2, the scalar touch test and neighbour scan)
// or "x86-64-v4" (AVX-512: packs of 8, the packed touch test and neighbour scan).
std::string kernel_build();
// Called first in main. In an installed portable build that has its x86-64-v4 twin
// (libexec/chutelab/chutelab-x86-64-v4), replaces the process with the twin when the CPU
// supports x86-64-v4 and CHUTELAB_KERNELS is unset or "auto"; CHUTELAB_KERNELS=portable keeps
// this binary, =x86-64-v4 demands the twin. The choice depends only on the CPU and that variable,
// so the same installation on the same machine always runs the same code (the same bits).
// Returns an exit code (2) when CHUTELAB_KERNELS cannot be honoured, else 0 (go on here).
int start_kernel_build(char** argv);

}  // namespace chute
