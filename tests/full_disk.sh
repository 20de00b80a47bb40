#!/bin/sh
# full_disk.sh EXPECT_EXIT GEN [SHOT MESH]: on a real full filesystem (a 64 KiB tmpfs mounted
# on a fresh folder, then filled), every writer exits 1 with one line naming its output and
# "No space left on device", the good file it would have replaced is kept, and nothing else
# is left. Mounting needs the privilege to: without it the test exits 77 (ctest: skipped).
expect=$1; gen=$2; shot=$3; mesh=$4
export LC_ALL=C
dir=$(mktemp -d) || exit 1
if ! mount -t tmpfs -o size=64k tmpfs "$dir" 2>/dev/null; then
  rmdir "$dir"; echo "cannot mount a tmpfs here: skipped"; exit 77
fi
trap 'cd /; umount "$dir"; rmdir "$dir"' EXIT
cd "$dir" || exit 1
fail() { echo "$*"; exit 1; }
goods="x.obj x.ply x.off x.stl x.om"
[ -n "$shot" ] && goods="$goods x.png x.jpg"
for f in $goods; do echo good > $f; done
head -c 1M /dev/zero > filler 2>/dev/null  # stops when the disk is full
[ "$(stat -c %s filler)" -lt 1048576 ] || fail "the tmpfs did not fill"
for ext in obj ply off stl om; do
  "$expect" 1 "x.$ext: cannot write: No space left on device" "$gen" torus -o x.$ext || fail "meshlit-gen .$ext"
done
if [ -n "$shot" ]; then
  for ext in png jpg; do
    "$expect" 1 "x.$ext: cannot write: No space left on device" "$shot" "$mesh" --size 64x48 -o x.$ext || fail "meshlit-shot .$ext"
  done
  "$expect" 1 "vertex.glsl: cannot write: No space left on device" "$shot" "$mesh" --size 64x48 --dump-shaders . -o y.png || fail "--dump-shaders"
fi
for f in $goods; do [ "$(cat $f)" = good ] || fail "$f was not kept"; done
left=$(ls -A | tr '\n' ' ')
[ "$left" = "$(echo filler $goods | tr ' ' '\n' | sort | tr '\n' ' ')" ] || fail "the folder holds: $left"
echo "ok: every writer refused the full disk, kept the good files and left nothing else"
