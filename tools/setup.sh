# Shared by tools/demo and tools/test (sourced, not run): install the Debian 12 packages the
# build and tests need (only the missing ones), then configure and build Release in build/.
set -euo pipefail

BRAINSHIFT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BRAINSHIFT_BUILD_DIR:-$BRAINSHIFT_ROOT/build}"
JOBS="${BRAINSHIFT_JOBS:-2}"   # CGAL Mesh_3 needs ~2.3 GiB per compile job

# Every Debian package the build, the tests and the demo use.
BRAINSHIFT_PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libinsighttoolkit5-dev libgdcm-tools libvtk9-dev libcgal-dev libtet1.5-dev
  nlohmann-json3-dev libgtest-dev libcli11-dev libsuitesparse-dev zlib1g-dev
  libhdf5-dev  # HDF5 of ITK's .h5 transforms, used directly to silence its error printing
  libopenblas0-openmp  # optimised BLAS for CHOLMOD (Debian defaults to the ~10x slower reference BLAS)
  python3-matplotlib  # PNG plots of tools/bench/bench_register (run with /usr/bin/python3)
  elastix  # B-spline intensity registration, the baseline of tools/bench/bench_elastix (docs/benchmarks.md)
)

install_packages() {
  local missing=()
  for p in "${BRAINSHIFT_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "[setup] all ${#BRAINSHIFT_PACKAGES[@]} Debian packages present"
    return
  fi
  echo "[setup] installing: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "[setup] need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build_release() {
  echo "[setup] building Release in $BUILD_DIR with $JOBS jobs"
  cmake -S "$BRAINSHIFT_ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$BUILD_DIR" -j "$JOBS"
}
