#!/usr/bin/env bash
# Installs the Debian 12 packages smear builds, tests and renders with.
# A no-op when every package is already present, so it is safe to run before
# every build. Root is expected (no sudo); nothing is downloaded beyond
# Debian's own package registry.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git clang-format
  # the libFuzzer targets (scripts/fuzz.sh); the runtime is only recommended by clang
  clang libclang-rt-14-dev
  # libraries (see DEVELOPERS.md for why each)
  libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev
  libglm-dev libtinyobjloader-dev libtbb-dev libtomlplusplus-dev
  libcli11-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcairo2-dev libtinygltf-dev nlohmann-json3-dev
  # preview video, figure fonts
  ffmpeg fonts-dejavu-core
  # the farm integration test
  slurm-wlm munge
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: error: installing packages needs root (run as root; this script does not use sudo)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
