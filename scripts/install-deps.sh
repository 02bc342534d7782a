#!/usr/bin/env bash
# Installs the Debian packages the project needs, only those that are missing.
# Usage: scripts/install-deps.sh [build|pipeline|all|slurm]   (default: build)
#   build    : compiler, CMake and the C++ libraries (what `make build`, `make programs` and `make sanitize` need)
#   pipeline : adds Snakemake, Python figure libraries and LaTeX (what `make all` and `make test` need: they ask
#              for it as `all`, the same set; the test suite runs the pipeline)
#   slurm    : adds a one-node SLURM cluster with accounting (what `make slurm-test` needs; not part of all)
set -euo pipefail
what=${1:-build}
build_pkgs=(g++ cmake make pkg-config libeigen3-dev libgsl-dev libhdf5-dev libceres-dev
            libyaml-cpp-dev libcli11-dev libgtest-dev libbenchmark-dev hdf5-tools nlohmann-json3-dev libhwy-dev)
pipeline_pkgs=(snakemake python3-matplotlib python3-h5py python3-numpy python3-scipy python3-yaml python3-jsonschema
               texlive-latex-base texlive-latex-recommended texlive-latex-extra texlive-fonts-recommended
               texlive-science latexmk poppler-utils strace)
slurm_pkgs=(slurm-wlm slurmdbd munge mariadb-server)
pkgs=("${build_pkgs[@]}")
if [ "$what" = pipeline ] || [ "$what" = all ] || [ "$what" = slurm ]; then pkgs+=("${pipeline_pkgs[@]}"); fi
if [ "$what" = slurm ]; then pkgs+=("${slurm_pkgs[@]}"); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
