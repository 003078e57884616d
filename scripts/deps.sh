#!/usr/bin/env bash
# Installs the Debian 12 packages myofem needs, only those missing. Sourced by the other
# scripts; runs apt-get as root, or through sudo.
set -euo pipefail

# What building the programs and their package takes (MYOFEM_DEPS=build: the container image's
# build stage installs these only) ...
MYOFEM_PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libsuitesparse-dev libopenblas-dev   # FEM: Eigen, CHOLMOD, optimised BLAS
  libcli11-dev libyaml-cpp-dev libspdlog-dev         # command lines, configs, daemon logging
  cyclonedds-dev cyclonedds-tools                    # DDS: C API, idlc, ddsperf
  libsqlite3-dev                                     # recordings
  libwebsockets-dev                                  # the dashboard bridge
  help2man                                           # man pages from --help
  file dpkg-dev                                      # cpack -G DEB: its dependency scan
)
# ... and what the tests, the benchmarks and the demo add.
if [ "${MYOFEM_DEPS:-all}" != build ]; then
  MYOFEM_PACKAGES+=(
    clang-format                                     # the lint test
    sqlite3                                          # the tests read recordings with it
    libbiosig-dev biosig-tools                       # cross-check the EDF/GDF reader (save2gdf)
    libgtest-dev libgmock-dev libbenchmark-dev       # tests and benchmarks
    gmsh tetgen                                      # real mesh generators the tests use
    gnuplot-nox                                      # figures
    python3                                          # the docs check
    python3-vtk9                                     # VTK's own reader opens the exported surfaces
    openssl                                          # a lab's PKI for DDS Security
    iproute2                                         # two hosts on one machine (network tests)
    debootstrap                                      # a fresh Debian root for the package test
    podman runc                                      # the container image's test
    chromium                                         # the dashboard's browser test
  )
fi
# Node.js and npm serve the page's packages (three.js, uPlot) and run the browser test; a
# machine that has them (any Node 18+) keeps its own, else Debian's.
command -v node >/dev/null || MYOFEM_PACKAGES+=(nodejs)
command -v npm >/dev/null || MYOFEM_PACKAGES+=(npm)

myofem_install_deps() {
  local missing=()
  for p in "${MYOFEM_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# Installs the dashboard page's npm packages (clients/dashboard/web/node_modules) from the
# committed lockfile, when missing or older than the lockfile.
myofem_install_web() {
  local web
  web="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/clients/dashboard/web"
  if [ ! -f "$web/node_modules/.package-lock.json" ] ||
    [ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]; then
    echo "installing the dashboard's npm packages (npm ci in $web)"
    (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

# Configures build/ (Release, warnings as errors unless MYOFEM_WERROR=OFF: the demo and the
# tests share one configuration, so switching between them does not rebuild; MYOFEM_BUILD_TESTS
# and MYOFEM_BUILD_BENCH=OFF leave those out) and builds the given targets (all when none).
myofem_build() {
  local root
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DMYOFEM_WERROR="${MYOFEM_WERROR:-ON}" -DMYOFEM_BUILD_TESTS="${MYOFEM_BUILD_TESTS:-ON}" \
    -DMYOFEM_BUILD_BENCH="${MYOFEM_BUILD_BENCH:-ON}" >/dev/null
  local targets=()
  for t in "$@"; do targets+=(--target "$t"); done
  cmake --build "$root/build" -j "$(nproc)" "${targets[@]}"
}
