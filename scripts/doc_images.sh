#!/bin/sh
# The overlay pictures of docs/inspection.md, one 320x240 PNG an overlay, headless through
# OSMesa: scripts/doc_images.sh [BUILD] (default build/). Run from the repository's top.
set -eu
shot="${1:-build}/app/meshlit-shot"
out=docs/overlays
mkdir -p "$out"
s() { name=$1; shift; env -u DISPLAY "$shot" --size 320x240 --show "$name" -o "$out/$name.png" "$@"; }
s wireframe data/meshes/quadtorus.obj --view iso
s vertex-normals data/meshes/icosphere.obj --view iso --glyph-scale 0.08
s face-normals tests/data/fix_cube_inconsistent_winding.obj --view iso --glyph-scale 0.12 --orient
s lights --scene data/scenes/spotlight.json --zoom 0.6
s suspects data/meshes/heightfield.obj --view iso
s boundary data/meshes/teapot.obj --up +Z --view iso
s non-manifold tests/data/fix_nonmanifold_edge.obj --azimuth 35 --elevation 25 --zoom 0.8
s flipped tests/data/fix_cube_inconsistent_winding.obj --view iso
s components data/meshes/teapot.obj --up +Z --view iso
