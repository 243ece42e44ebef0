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

# Only for tools/fuzz (libFuzzer is clang's) and tools/test, which runs it.
BRAINSHIFT_FUZZ_PACKAGES=(clang libclang-rt-14-dev)

# install_packages [PACKAGE...]: the project's packages, or the ones named.
install_packages() {
  local wanted=("${BRAINSHIFT_PACKAGES[@]}")
  [ $# -gt 0 ] && wanted=("$@")
  local missing=()
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "[setup] all ${#wanted[@]} Debian packages present"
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

# tools/test --sanitize: the whole suite with AddressSanitizer and UndefinedBehaviorSanitizer.
build_sanitize() {
  local dir="${BRAINSHIFT_SANITIZE_BUILD_DIR:-$BRAINSHIFT_ROOT/build-sanitize}"
  echo "[setup] building ASan+UBSan in $dir with $JOBS jobs"
  cmake -S "$BRAINSHIFT_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DBRAINSHIFT_SANITIZE=ON
  cmake --build "$dir" -j "$JOBS"
}

# tools/fuzz: the libFuzzer harnesses only (tests/fuzz), with clang.
build_fuzz() {
  local dir="${BRAINSHIFT_FUZZ_BUILD_DIR:-$BRAINSHIFT_ROOT/build-fuzz}"
  echo "[setup] building the fuzz harnesses in $dir with $JOBS jobs"
  CC=clang CXX=clang++ cmake -S "$BRAINSHIFT_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release \
    -DBRAINSHIFT_FUZZ=ON -DBRAINSHIFT_BUILD_TESTS=OFF
  cmake --build "$dir" -j "$JOBS" --target fuzz_image_reader fuzz_surface_reader fuzz_markups_reader fuzz_table_reader fuzz_scene
}
