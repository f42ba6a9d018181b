#!/usr/bin/env bash
# The .deb that scripts/package.sh builds, checked as a user gets it: what it holds, its Depends
# (dpkg-shlibdeps: run-time library packages, no -dev), and the program extracted from it:
# --version, `check` on a shipped scene and a short real run, with each kernel build it carries
# (portable x86-64, and x86-64-v4 where this CPU has AVX-512). Each build run twice gives the same
# bits; the two builds agree to round-off on a short run.
# Usage: bash tests/install/test_package.sh PATH.deb   (run by scripts/package.sh)
set -euo pipefail
deb="$1"
fail() { echo "FAILED: $*" >&2; exit 1; }
has_v4() {  # the CPU has x86-64-v4's AVX-512 subsets
  for f in avx512f avx512bw avx512cd avx512dq avx512vl; do grep -qw "$f" /proc/cpuinfo || return 1; done
}

list="$(dpkg-deb -c "$deb")"
for f in ./usr/bin/chutelab ./usr/libexec/chutelab/chutelab-x86-64-v4 ./usr/share/chutelab/scenes/quick.toml \
         ./usr/share/chutelab/bench/lammps.in ./usr/share/man/man1/chutelab.1.gz ./usr/share/doc/chutelab/README.md \
         ./usr/share/doc/chutelab/scenes.md; do
  grep -q " $f\$" <<<"$list" || fail "$deb does not hold $f"
done
depends="$(dpkg-deb -f "$deb" Depends)"
echo "Depends: $depends"
for lib in libc6 libstdc++6 libgomp1 libhdf5 libvtk9 libtomlplusplus; do
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib"
done
! grep -q -- '-dev\b' <<<"$depends" || fail "Depends names a -dev package"

root="$(mktemp -d "${TMPDIR:-/tmp}/chutelab-deb-XXXX")"
trap 'rm -rf "$root"' EXIT
dpkg-deb -x "$deb" "$root"
bin="$root/usr/bin/chutelab"
cd "$root"   # not the source tree
export XDG_CACHE_HOME="$root/cache"   # its own base cache: the first run pours the base, the others reuse it
v4=0; has_v4 && v4=1
CHUTELAB_KERNELS=portable "$bin" --version | grep -q "kernels built for x86-64;" || fail "portable --version"
if [ "$v4" = 1 ]; then
  builds="portable x86-64-v4"
  "$bin" --version | grep -q "kernels built for x86-64-v4;" || fail "AVX-512 CPU, but not the x86-64-v4 build by default"
else
  builds="portable"
  "$bin" --version | grep -q "kernels built for x86-64;" || fail "--version"
  set +e; CHUTELAB_KERNELS=x86-64-v4 "$bin" --version 2>"$root/err"; rc=$?; set -e
  [ "$rc" = 2 ] && grep -q "lacks AVX-512" "$root/err" || fail "CHUTELAB_KERNELS=x86-64-v4 on a CPU without AVX-512"
fi
set +e; CHUTELAB_KERNELS=avx9 "$bin" --version 2>"$root/err"; rc=$?; set -e
[ "$rc" = 2 ] && grep -q 'CHUTELAB_KERNELS: value "avx9" is not known; allowed: auto, portable, x86-64-v4' "$root/err" \
  || fail "unknown CHUTELAB_KERNELS"

scene="$root/usr/share/chutelab/scenes/quick.toml"
short=(--set protocol.erase_duration=0.5 --set protocol.relax_duration=1 --set protocol.measure_duration=1
       --set output.plots=false --threads 1)
for k in $builds; do
  out="$(CHUTELAB_KERNELS=$k "$bin" check "$scene")"
  grep -q "quick.toml: valid" <<<"$out" || fail "check ($k): $out"
  for rep in 1 2; do
    CHUTELAB_KERNELS=$k OMP_WAIT_POLICY=passive "$bin" run "$scene" --out "$root/run-$k-$rep" "${short[@]}" >"$root/log-$k-$rep" 2>&1 \
      || { cat "$root/log-$k-$rep"; fail "run ($k)"; }
  done
  cmp -s "$root/run-$k-1/timeseries.csv" "$root/run-$k-2/timeseries.csv" || fail "$k: two runs differ"
done
if [ "$v4" = 1 ]; then
  # The same chute with either build: the same physics, round-off apart (the last kinetic energy).
  python3 - "$root/run-portable-1/timeseries.csv" "$root/run-x86-64-v4-1/timeseries.csv" <<'PY' || fail "builds disagree"
import csv, sys
rows = [list(csv.DictReader(open(f))) for f in sys.argv[1:]]
a, b = rows[0][-1], rows[1][-1]
key = next(k for k in a if k.lower() in ("ke", "ke_per_grain", "kinetic_energy"))
ka, kb = float(a[key]), float(b[key])
print(f"last {key}: portable {ka!r}, x86-64-v4 {kb!r}, relative difference {abs(ka - kb) / abs(ka):.2e}")
sys.exit(0 if abs(ka - kb) <= 1e-6 * abs(ka) and len(rows[0]) == len(rows[1]) else 1)
PY
fi
echo "package $deb: contents, Depends, check and a short run with: $builds"
