#!/usr/bin/env bash
# Installs what lmm needs to build, test and render on Debian 12 (bookworm). Run as root.
# --test also installs Chromium, in which a test opens the HTML report (it is skipped without);
# --fuzz also installs clang and its runtime libraries (libFuzzer, the sanitizers) for the fuzzing
# build (README.md, section Fuzzing).
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libembree-dev libtbb-dev libopenimageio-dev libopenexr-dev openimageio-tools
  libcli11-dev libfmt-dev libtinyobjloader-dev libtinygltf-dev
  libgtest-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  assimp-testmodels fonts-dejavu-core gnuplot-nox
)
for option in "$@"; do
  case "$option" in
    --test) packages+=(chromium) ;;
    --fuzz) packages+=(clang libclang-rt-14-dev) ;;
    *) echo "usage: $0 [--test] [--fuzz]" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
