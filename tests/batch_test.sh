#!/bin/sh
# batch_test.sh SHOT BATCHDATA CASE [FLAGS...]: meshlit-shot --batch as a user runs it, in the
# current (fresh) folder, on BATCHDATA/list.txt (tests/data/batch). Fails with a message.
#   matches     every image is the single call's, byte for byte (FLAGS for both)
#   failures    exit 3, the bad and the missing item's lines, the summary, the rest written
#   shards      --shard 1/2 and 2/2 give the unsharded set exactly, disjointly
#   jobs        --jobs 2 gives the same files, exit 3, one summary with the whole counts
#   programs    five meshes under one scene build one shader program
#   unwritable  an output that cannot be written fails that item only
#   crLines     a list whose lines end in a lone CR (or CRLF) is one path a line, as with LF
set -u
shot=$1; data=$2; case=$3; shift 3
list=$data/list.txt
fail() { echo "FAIL: $*"; exit 1; }

# Item -> the single call that must give the same image (list.txt, in order).
singles() {
  printf '%s\n' \
    "cube.png|$data/../../../data/meshes/cube.obj" \
    "small-flat.png|--scene $data/small-flat.json" \
    "ok_cube_ascii.png|$data/../ok_cube_ascii.ply" \
    "ok_cube_binary.png|$data/../ok_cube_binary.stl" \
    "ok_cube.png|$data/../ok_cube.off" \
    "teapot-brass.png|--scene $data/../../../data/scenes/teapot-brass.json" \
    "ok_cube-2.png|$data/../ok_cube.om"
}
expected="cube.png ok_cube-2.png ok_cube.png ok_cube_ascii.png ok_cube_binary.png small-flat.png teapot-brass.png "
files() { (cd "$1" && LC_ALL=C ls -A | tr '\n' ' '); }

case $case in
matches)
  env -u DISPLAY "$shot" --batch "$list" -o batch "$@" 2>err.txt
  [ $? -eq 3 ] || fail "expected exit 3: $(cat err.txt)"
  [ "$(files batch)" = "$expected" ] || fail "batch wrote: $(files batch)"
  mkdir single
  singles | while IFS='|' read -r name args; do
    # shellcheck disable=SC2086
    env -u DISPLAY "$shot" $args -o "single/$name" "$@" || fail "single call $args"
    cmp -s "single/$name" "batch/$name" || fail "$name differs from the single call's ($args)"
  done || exit 1
  ;;
failures)
  env -u DISPLAY "$shot" --batch "$list" -o out --size 32x24 >/dev/null 2>err.txt
  [ $? -eq 3 ] || fail "expected exit 3: $(cat err.txt)"
  [ "$(wc -l <err.txt)" -eq 3 ] || fail "expected 3 lines on stderr: $(cat err.txt)"
  grep -qx "meshlit-shot: $data/../bad_nan.obj:line 3: .*" err.txt || fail "no bad_nan line: $(cat err.txt)"
  grep -qx "meshlit-shot: $data/no_such_mesh.obj: cannot open: No such file or directory" err.txt ||
    fail "no missing-file line: $(cat err.txt)"
  tail -n 1 err.txt | grep -qx "meshlit-shot: 7 rendered, 2 failed, 3 shader programs built" ||
    fail "summary: $(tail -n 1 err.txt)"
  [ "$(files out)" = "$expected" ] || fail "wrote: $(files out)"
  # The same single call prints the same line.
  env -u DISPLAY "$shot" "$data/../bad_nan.obj" -o x.png 2>single.txt
  grep -qxF "$(cat single.txt)" err.txt || fail "single call says $(cat single.txt)"
  ;;
shards)
  env -u DISPLAY "$shot" --batch "$list" -o whole --size 32x24 2>/dev/null
  for k in 1 2; do
    env -u DISPLAY "$shot" --batch "$list" -o "part$k" --size 32x24 --shard $k/2 2>/dev/null
  done
  # Items 1, 3, 5, 7, 9 and 2, 4, 6, 8 of the list (the 4th and 9th fail), with the names
  # the whole list gives them.
  [ "$(files part1)" = "cube.png ok_cube_ascii.png ok_cube_binary.png teapot-brass.png " ] ||
    fail "1/2 wrote $(files part1)"
  [ "$(files part2)" = "ok_cube-2.png ok_cube.png small-flat.png " ] ||
    fail "2/2 wrote $(files part2)"
  mkdir joined && cp part1/* part2/* joined/
  [ "$(files joined)" = "$(files whole)" ] || fail "joined $(files joined), whole $(files whole)"
  for f in whole/*; do cmp -s "$f" "joined/${f#whole/}" || fail "$f differs"; done
  ;;
jobs)
  env -u DISPLAY "$shot" --batch "$list" -o whole --size 32x24 2>/dev/null
  env -u DISPLAY "$shot" --batch "$list" -o two --size 32x24 --jobs 2 2>err.txt
  [ $? -eq 3 ] || fail "expected exit 3: $(cat err.txt)"
  [ "$(grep -c 'rendered' err.txt)" -eq 1 ] || fail "expected one summary: $(cat err.txt)"
  # Each of the two workers builds its own programs.
  tail -n 1 err.txt | grep -qx "meshlit-shot: 7 rendered, 2 failed, [0-9]* shader programs built" ||
    fail "summary: $(tail -n 1 err.txt)"
  [ "$(files two)" = "$(files whole)" ] || fail "--jobs 2 wrote $(files two)"
  for f in whole/*; do cmp -s "$f" "two/${f#whole/}" || fail "$f differs"; done
  ;;
programs)
  env -u DISPLAY "$shot" --batch "$data/same-scene.txt" -o out --size 32x24 --stats >stats.txt 2>err.txt ||
    fail "exit $?: $(cat err.txt)"
  [ "$(cat err.txt)" = "meshlit-shot: 5 rendered, 0 failed, 1 shader program built" ] ||
    fail "summary: $(cat err.txt)"
  [ "$(grep -o '"program_builds":[0-9]*' stats.txt | tr '\n' ' ')" = \
    '"program_builds":1 "program_builds":0 "program_builds":0 "program_builds":0 "program_builds":0 ' ] ||
    fail "per item: $(grep -o '"program_builds":[0-9]*' stats.txt | tr '\n' ' ')"
  ;;
unwritable)
  mkdir -p out/ok_cube.png
  env -u DISPLAY "$shot" --batch "$list" -o out --size 32x24 2>err.txt
  [ $? -eq 3 ] || fail "expected exit 3: $(cat err.txt)"
  grep -q "^meshlit-shot: out/ok_cube.png: is a directory, not a regular file" err.txt ||
    fail "no line for the output: $(cat err.txt)"
  tail -n 1 err.txt | grep -q ": 6 rendered, 3 failed," || fail "summary: $(tail -n 1 err.txt)"
  [ "$(files out)" = "$expected" ] && test -d out/ok_cube.png || fail "wrote: $(files out)"
  ;;
crLines)
  # Was: a CR-only list was one path, "a.off\rb.ply\r", which did not exist.
  for sep in '\r' '\r\n'; do
    printf "%s$sep%s$sep" "$data/../ok_cube.off" "$data/../ok_cube_ascii.ply" > list.txt
    rm -rf out
    env -u DISPLAY "$shot" --batch list.txt -o out --size 32x24 2>err.txt ||
      fail "exit $? with $sep: $(cat err.txt)"
    [ "$(files out)" = "ok_cube.png ok_cube_ascii.png " ] || fail "wrote with $sep: $(files out)"
  done
  ;;
*) fail "unknown case $case" ;;
esac
echo "ok: $case"
