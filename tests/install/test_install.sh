#!/usr/bin/env bash
# cmake --install into a temporary prefix; the installed chutelab finds its shipped scenes and
# checks one; the man page and the docs are in place. Run by ctest (CMakeLists.txt).
set -euo pipefail
build="$1"; cmake="${2:-cmake}"
prefix="$(mktemp -d "${TMPDIR:-/tmp}/chutelab-install-XXXX")"
trap 'rm -rf "$prefix"' EXIT
"$cmake" --install "$build" --prefix "$prefix" >/dev/null
fail() { echo "FAILED: $*" >&2; exit 1; }
[ -x "$prefix/bin/chutelab" ] || fail "no bin/chutelab"
[ -f "$prefix/share/chutelab/scenes/quick.toml" ] || fail "no shipped scenes"
[ -f "$prefix/share/man/man1/chutelab.1.gz" ] || fail "no man page"
[ -f "$prefix/share/doc/chutelab/README.md" ] || fail "no README"
[ -f "$prefix/share/doc/chutelab/scenes.md" ] || fail "no docs"
zcat "$prefix/share/man/man1/chutelab.1.gz" | grep -q '^\.SH COMMANDS' || fail "man page without commands"
cd "$prefix"   # not the source tree: the binary must find the installed scenes itself
out="$("$prefix/bin/chutelab" check "$prefix/share/chutelab/scenes/quick.toml" -o "$prefix/run-check")"
echo "$out"
grep -q "quick.toml: valid" <<<"$out" || fail "check did not pass"
grep -q "flowing grains" <<<"$out" || fail "no grain counts"
[ ! -e "$prefix/run-check" ] || fail "check made the run folder"
# The serve default scene comes from the installed share/chutelab/scenes.
"$prefix/bin/chutelab" help serve | grep -q -- "--threads" || fail "help serve"
echo "installed and checked in $prefix"
