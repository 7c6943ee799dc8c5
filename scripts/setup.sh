#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs what libdda needs and is missing; quick when everything is present.
# Debian packages (run as root): compilers' libraries; PyPI: Python build and plot tools.
set -euo pipefail

debian_packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  libboost-dev libboost-program-options-dev
  libsundials-dev libgsl-dev libgtest-dev libsuitesparse-dev nlohmann-json3-dev
  libopenblas-dev liblapacke-dev  # cblas.h and lapack.h: the engine's supernodal kernel's BLAS and LAPACK
  clang-14 libclang-rt-14-dev   # libFuzzer and the sanitizer runtimes for the checked builds
  doxygen                       # the C++ API reference (scripts/docs.sh)
)
python_packages=(pybind11 scikit-build-core numpy matplotlib pytest meshio dask distributed hypothesis tqdm
                 vtk                                        # VTK's own reader checks the .vtu files
                 pybind11-stubgen==3.0.0                    # the extension's stubs (scripts/stubs.py); pinned as in pyproject.toml
                 sphinx myst-parser breathe sphinx-gallery)  # the last four: scripts/docs.sh

missing=()
for p in "${debian_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

python=${PYTHON:-python3}
pymissing=()
for p in "${python_packages[@]}"; do
  name=${p%%==*}  # a pinned package (NAME==VERSION) is missing when another version is installed
  have=$("$python" -m pip show "$name" 2>/dev/null | sed -n 's/^Version: //p' || true)  # pip show fails for a package that is absent
  if [ -z "$have" ] || { [ "$name" != "$p" ] && [ "$have" != "${p#*==}" ]; }; then pymissing+=("$p"); fi
done
if [ ${#pymissing[@]} -gt 0 ]; then
  echo "setup: installing Python packages: ${pymissing[*]}"
  "$python" -m pip install -q "${pymissing[@]}"
fi
echo "setup: all dependencies present"
