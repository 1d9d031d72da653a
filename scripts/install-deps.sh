#!/usr/bin/env bash
# Install every build, test and plotting dependency from Debian packages (idempotent: a
# machine that has them all is left alone, so CI pays nothing on the second run).
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libgsl-dev libeigen3-dev libfftw3-dev libcli11-dev libtomlplusplus-dev libnetcdf-dev nlohmann-json3-dev libhwy-dev
  libgtest-dev libgmock-dev libbenchmark-dev libopenmpi-dev openmpi-bin
  python3-matplotlib python3-numpy python3-scipy python3-netcdf4
)
# --with-lammps: also LAMMPS (GRANULAR package): the library behind `ripples-mpi dem --engine lammps`
# (rebuild after installing it) and the lmp binary, the baseline of bench/compare_lammps.sh.
[[ "${1:-}" == "--with-lammps" ]] && packages+=(lammps liblammps-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=(); [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
