#!/usr/bin/env bash
# Installs every Debian 12 package radar4d needs to build, run and test.
# Idempotent: packages already present are skipped, so rerunning is cheap.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libembree-dev libtbb-dev
  libosmesa6-dev
  libassimp-dev assimp-testmodels
  libpcl-dev
  libeigen3-dev
  libopencv-dev
  libtorch-dev libopenblas0-pthread
  libyaml-cpp-dev
  libcli11-dev libspdlog-dev nlohmann-json3-dev libxtensor-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-torch
)

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
