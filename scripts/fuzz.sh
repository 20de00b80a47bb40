#!/usr/bin/env bash
# A fuzz pass: builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs
# each for SECONDS (default 30) from a seed corpus made of data/ and tests/data/. A crash
# leaves its input in build-fuzz/crash-*; make it a regression file in tests/data/ with a test.
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
# Line tables only (-g1): a crash's stack still names file and line, and full debug info
# (-g) is much of the compile time (gcc, read_test.cpp at -O1: 89 s with -g, 61 s with -g1).
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DMESHLIT_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" >/dev/null
cmake --build build-fuzz -j2 --target fuzz_obj fuzz_off fuzz_ply fuzz_stl fuzz_scene fuzz_om fuzz_vtk fuzz_vtp >/dev/null
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# OpenMesh and VTK are not instrumented; leaks inside them are not ours (none seen so far).
export ASAN_OPTIONS=detect_leaks=1
# One target: its seeds, then SECONDS of fuzzing; the result in build-fuzz/fuzz-TARGET.status.
fuzz_one() {
  local target=$1 seeds=build-fuzz/seeds-$1 corpus=build-fuzz/corpus-$1
  rm -rf "$seeds"; mkdir -p "$seeds" "$corpus"
  if [ "$target" = scene ]; then
    cp data/scenes/*.json tests/data/*.json "$seeds"/ 2>/dev/null || true
    printf 'newmtl a\nKa 0.1 0.2 0.3\nKd 1 0 0\nKs 1 1 1\nNs 50\nd 0.5\n' > "$seeds/a.mtl"
  else
    cp data/meshes/*."$target" tests/data/*."$target" "$seeds"/ 2>/dev/null || true
    # PLY: the cube with its elements in every order, in every format (tests/fuzz/ply_seeds.py).
    if [ "$target" = ply ]; then python3 tests/fuzz/ply_seeds.py "$seeds"; fi
  fi
  # VTK 9.1's XML and legacy readers leak on some of their own error paths (an array iterator in
  # vtkXMLReader::ReadArrayValues): tests/fuzz/lsan_vtk.supp names them; meshlit's leaks still count.
  local supp=
  case $target in vtk|vtp) supp=suppressions=$PWD/tests/fuzz/lsan_vtk.supp ;; esac
  if (cd build-fuzz && LSAN_OPTIONS=$supp ./tests/fuzz/fuzz_$target -max_total_time="$seconds" \
        -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 "corpus-$target" "seeds-$target" \
        > "fuzz-$target.log" 2>&1); then
    echo ok > "build-fuzz/fuzz-$target.status"
  else
    echo failed > "build-fuzz/fuzz-$target.status"
  fi
}
# Two targets at a time, one a core; each reported in turn once both have ended.
status=0
set -- obj off ply stl scene om vtk vtp
while [ $# -gt 0 ]; do
  pair="$1 ${2:-}"
  for target in $pair; do fuzz_one "$target" & done
  wait
  for target in $pair; do
    echo "fuzz_$target: $(ls "build-fuzz/seeds-$target" | wc -l) seeds, ${seconds}s"
    if [ "$(cat "build-fuzz/fuzz-$target.status")" != ok ]; then
      echo "fuzz_$target FAILED: see build-fuzz/fuzz-$target.log"; tail -30 "build-fuzz/fuzz-$target.log"; status=1
    fi
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/fuzz-$target.log" | sed 's/^/  /'
    grep -E "cov: [0-9]+" -o "build-fuzz/fuzz-$target.log" | tail -1 | sed 's/^/  /'
  done
  shift $(( $# >= 2 ? 2 : 1 ))
done
exit $status
