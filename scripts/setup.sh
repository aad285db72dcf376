#!/usr/bin/env bash
# Installs every Debian package gammarl needs. Idempotent; run as root (or with sudo)
# on Debian 12. Only Debian's own repositories are used.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libgtest-dev libgmock-dev libbenchmark-dev   # tests and benchmarks
  libtorch-dev libopenblas0-pthread            # networks + autograd; fast BLAS (docs/architecture.md)
  libmujoco-dev                                # manipulator kinematics and collisions
  libcli11-dev                                 # command-line parsing
  libtomlplusplus-dev                          # TOML configs and recordings
  nlohmann-json3-dev                           # JSON output (play --export, sweep --status --json)
  libeigen3-dev                                # vectorised element-wise work in nn/dense
  libfmt-dev                                   # formatting
  libxxhash-dev                                # checkpoint checksums (docs/reliability.md)
  libonnx-dev libprotobuf-dev python3-onnx     # gammarl export --format onnx and its check (docs/export.md)
  python3-matplotlib                           # the report's figures (scripts/plot_report.py)
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python package and its tests (docs/python.md)
  python3-pip python3-setuptools python3-wheel python3-venv python3-build  # pip install . and wheels, offline (docs/python.md)
  slurm-wlm munge                              # sweeps as Slurm job arrays; CI starts a one-node cluster (docs/cluster.md)
  libopenmpi-dev openmpi-bin                   # data-parallel PPO over MPI (mpirun -np R gammarl train; docs/cluster.md)
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
