#!/bin/sh
# mutant_smoke.sh MUTANTS_PY OUTDIR COUNT SEED -- COMMAND... : byte-mutants of every FILE given
# after "--files", each handed to COMMAND (the mutant's path replaces {}), must end with exit 0
# or 3 within 10 s: a crash, an abort, a sanitizer report (exit 1), any other code or a timeout
# fails the test, and the offending mutants are kept in OUTDIR/failed/ to reproduce.
#   mutant_smoke.sh scripts/mutants.py build/mutants 200 1 --files a.obj b.ply -- meshlit-info {}
set -u
gen=$1 out=$2 count=$3 seed=$4
shift 4
[ "$1" = --files ] || { echo "usage: see the header"; exit 2; }
shift
files=""
while [ $# -gt 0 ] && [ "$1" != -- ]; do files="$files $1"; shift; done
shift
rm -rf "$out"; mkdir -p "$out/failed"
total=0 ok=0 bad_input=0 failed=0
for f in $files; do
  name=$(basename "$f")
  dir="$out/$name"
  python3 "$gen" "$seed" "$count" "$f" "$dir" || { echo "cannot make mutants of $f"; exit 1; }
  for m in "$dir"/*; do
    total=$((total + 1))
    cmd=""
    for a in "$@"; do [ "$a" = "{}" ] && a=$m; cmd="$cmd '$a'"; done
    eval timeout 10 $cmd >/dev/null 2>"$out/stderr"
    code=$?
    case $code in
      0) ok=$((ok + 1)) ;;
      3) bad_input=$((bad_input + 1)) ;;
      *) failed=$((failed + 1)); cp "$m" "$out/failed/"
         echo "FAIL exit $code: $m: $(head -c 300 "$out/stderr" | tr '\n' ' ')" ;;
    esac
  done
done
echo "$total mutants: $ok read (exit 0), $bad_input refused (exit 3), $failed failed"
[ "$failed" -eq 0 ]
