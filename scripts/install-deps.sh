#!/usr/bin/env bash
# Installs the Debian 12 packages meshlit builds and tests with, only those missing.
# Run as root (or through sudo) on a fresh Debian 12 machine; safe to run again.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libvtk9-dev          # VTK 9.1: readers (.vtp, .vtk), rendering pipeline, vtkPolyDataNormals peer
  libopenmesh-dev      # OpenMesh 9.0: the mesh
  libglm-dev           # GLM: the CPU lighting reference
  libpng-dev           # PNG output (VTK's writer cannot choose libpng's row filter)
  libosmesa6-dev       # OSMesa (llvmpipe): offscreen rendering without X
  libgtest-dev         # GoogleTest
  libbenchmark-dev     # Google Benchmark
  nlohmann-json3-dev   # scene JSON
  python3-jsonschema   # tests/schema_test.py: docs/scene.schema.json against data/scenes
  libcli11-dev         # command-line arguments
  libvtk9-qt-dev qtbase5-dev  # the desktop app (Qt 5 Widgets + QVTKOpenGLNativeWidget)
  xvfb xauth           # a real X server for the app's tests
  libgl1-mesa-dri libglx-mesa0 fonts-dejavu-core  # llvmpipe over GLX for the app; a font for Qt
  clang libclang-rt-14-dev  # libFuzzer and the sanitizer runtimes for the fuzz pass
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then exec sudo "$0" "$@"; fi
  echo "install-deps: need root to install: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
