#!/usr/bin/env bash
# scripts/setup.sh — installs what ringpatch needs, idempotently, and says what it did:
#   Debian 12 packages (the dependency contract of docs/library.md) and a Python virtual environment in .venv
#   (numpy, h5py, matplotlib, nbclient, ipykernel, pytest, yt, pynbody + the ringpatch package, editable).
# A second run with everything present only checks, in a few seconds.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

debian_packages=(
  cmake ninja-build g++ pkg-config git
  libeigen3-dev libopenmpi-dev openmpi-bin libhdf5-openmpi-dev hdf5-tools
  libgsl-dev libfftw3-dev libtomlplusplus-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev clang-format
)
python_packages=(numpy h5py matplotlib nbclient nbformat ipykernel pytest yt pynbody)

missing=()
for p in "${debian_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#debian_packages[@]} Debian packages present"
else
  echo "setup: installing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
  echo "setup: installed ${#missing[@]} Debian package(s)"
fi

python=${RINGPATCH_PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating the Python virtual environment .venv with $($python --version 2>&1)"
  "$python" -m venv .venv
fi
if .venv/bin/python -c "import numpy, h5py, matplotlib, nbclient, nbformat, ipykernel, pytest, yt, pynbody" 2> /dev/null; then
  echo "setup: Python packages present in .venv"
else
  echo "setup: installing Python packages into .venv: ${python_packages[*]}"
  .venv/bin/python -m pip install -q --upgrade pip > /dev/null
  .venv/bin/python -m pip install -q "${python_packages[@]}"
fi
# The package must come from this checkout (the clone CI makes is not the developer's tree).
if [ "$(.venv/bin/python -c 'import ringpatch, os; print(os.path.dirname(os.path.dirname(ringpatch.__file__)))' 2> /dev/null)" != "$root/scripts/python" ]; then
  echo "setup: installing the ringpatch Python package (editable) from scripts/python"
  .venv/bin/python -m pip install -q --no-deps -e scripts/python > /dev/null
else
  echo "setup: ringpatch Python package installed from this checkout"
fi
echo "setup: done"
