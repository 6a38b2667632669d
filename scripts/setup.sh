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
  slurm-wlm munge
  clang-14 libclang-rt-14-dev lld
  librosbag-dev libsensor-msgs-dev libgeometry-msgs-dev libtf2-msgs-dev libroscpp-dev python3-rosbag
)

# The Slurm integration test (tests/slurm) starts these daemons itself; scripts/slurm submits with
# the clients.
SLURM_BINARIES=(slurmctld slurmd munged mungekey munge unmunge sbatch squeue sinfo scontrol scancel)

check_slurm_binaries() {
  local bin absent=()
  for bin in "${SLURM_BINARIES[@]}"; do
    command -v "$bin" >/dev/null 2>&1 || [ -x "/usr/sbin/$bin" ] || [ -x "/usr/bin/$bin" ] || absent+=("$bin")
  done
  if [ ${#absent[@]} -ne 0 ]; then
    echo "setup: slurm-wlm and munge are installed but ${absent[*]} not found" >&2
    exit 1
  fi
}

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  check_slurm_binaries
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# --force-unsafe-io: dpkg skips its fsync of every file it unpacks (gigabytes here: LibTorch,
# clang, PCL), time CI pays on every fresh machine; after a crash mid-install, rerun the script.
$SUDO apt-get install -y -qq --no-install-recommends -o Dpkg::Options::=--force-unsafe-io "${missing[@]}"
check_slurm_binaries
echo "setup: done"
