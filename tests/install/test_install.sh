#!/usr/bin/env bash
# cmake --install into a temporary prefix; the installed chutelab finds its shipped scenes and
# checks one; the man page and the docs are in place. Run by ctest (CMakeLists.txt).
set -euo pipefail
build="$1"; cmake="${2:-cmake}"
prefix="$(mktemp -d "${TMPDIR:-/tmp}/chutelab-install-XXXX")"
trap 'rm -rf "$prefix"' EXIT
"$cmake" --install "$build" --prefix "$prefix" >/dev/null
fail() { echo "FAILED: $*" >&2; exit 1; }
has_v4() {  # the CPU has x86-64-v4's AVX-512 subsets
  for f in avx512f avx512bw avx512cd avx512dq avx512vl; do grep -qw "$f" /proc/cpuinfo || return 1; done
}
[ -x "$prefix/bin/chutelab" ] || fail "no bin/chutelab"
[ -f "$prefix/share/chutelab/scenes/quick.toml" ] || fail "no shipped scenes"
[ -f "$prefix/share/man/man1/chutelab.1.gz" ] || fail "no man page"
[ -f "$prefix/share/doc/chutelab/README.md" ] || fail "no README"
[ -f "$prefix/share/doc/chutelab/scenes.md" ] || fail "no docs"
zcat "$prefix/share/man/man1/chutelab.1.gz" | grep -q '^\.SH COMMANDS' || fail "man page without commands"
cd "$prefix"   # not the source tree: the binary must find the installed scenes itself
# The installed copy, not the build tree's binary, and it finds its own prefix's scenes.
[ -f "$prefix/bin/chutelab" ] && [ ! -L "$prefix/bin/chutelab" ] || fail "bin/chutelab is not a copy of the program"
version="$("$prefix/bin/chutelab" --version)"
echo "$version"
grep -qF "scenes in $(cd "$prefix" && pwd -P)/share/chutelab/scenes)" <<<"$version" || fail "--version: not the installed scenes"
if [ -e "$build/twin-x86-64-v4/chutelab" ]; then  # a portable build: its AVX-512 twin installed beside it
  [ -x "$prefix/libexec/chutelab/chutelab-x86-64-v4" ] || fail "no libexec/chutelab/chutelab-x86-64-v4"
  CHUTELAB_KERNELS=portable "$prefix/bin/chutelab" --version | grep -q "kernels built for x86-64;" || fail "portable build"
  if has_v4; then
    grep -q "kernels built for x86-64-v4;" <<<"$version" || fail "an AVX-512 CPU, but not the x86-64-v4 twin"
    CHUTELAB_KERNELS=x86-64-v4 "$prefix/bin/chutelab" check "$prefix/share/chutelab/scenes/quick.toml" -o "$prefix/run-check" \
      | grep -q "quick.toml: valid" || fail "the twin's check"
  fi
fi
out="$("$prefix/bin/chutelab" check "$prefix/share/chutelab/scenes/quick.toml" -o "$prefix/run-check")"
echo "$out"
grep -q "quick.toml: valid" <<<"$out" || fail "check did not pass"
grep -q "flowing grains" <<<"$out" || fail "no grain counts"
[ ! -e "$prefix/run-check" ] || fail "check made the run folder"
# The serve default scene comes from the installed share/chutelab/scenes.
"$prefix/bin/chutelab" help serve | grep -q -- "--threads" || fail "help serve"
echo "installed and checked in $prefix"
