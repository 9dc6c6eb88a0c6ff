#!/usr/bin/env bash
# Installs the Debian packages flatchute needs, when they are missing: with no option, those it builds
# with; with one or more of
#   --figures  the Debian Python that draws the figures and reads the files in the tests
#              (/usr/bin/python3 with matplotlib, numpy, h5py and pandas);
#   --clients  the programs our files are tested with (clients_check.py, crate_jsonld_check.py):
#              LAMMPS, ASE, pyld (a JSON-LD processor);
#   --paraview ParaView's Python (pvbatch) and a virtual X server, that the XDMF test opens it with
#              (paraview_check.py; about 180 packages, so make test leaves it to make test-clients);
#   --bench    what make bench and make compare-lammps time and compare with: LAMMPS, GNU time;
#   --slurm    a one-node Slurm cluster for the campaign's Slurm test (tests/pipeline/slurm.sh).
# Needs root (or sudo).
set -euo pipefail
packages=()
for option in "$@"; do
  case "$option" in
    --figures) packages+=(python3 python3-matplotlib python3-numpy python3-h5py python3-pandas) ;;
    --clients) packages+=(lammps python3-ase python3-pyld) ;;
    --paraview) packages+=(python3-paraview xvfb xauth) ;;
    --bench) packages+=(lammps time) ;;
    --slurm) packages+=(slurm-wlm munge) ;;
    *) echo "install-deps.sh: unknown option '$option' (--figures, --clients, --paraview, --bench, --slurm)" >&2; exit 2 ;;
  esac
done
[ $# -eq 0 ] && packages=(cmake g++ make pkg-config git libeigen3-dev libhdf5-dev libgsl-dev libnlopt-dev
                          libnlopt-cxx-dev libfmt-dev catch2 libtomlplusplus-dev libcli11-dev librandom123-dev zlib1g-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
