#!/usr/bin/env bash
# Installs everything pendular needs to build, test and plot on Debian 12 (bookworm).
set -euo pipefail
packages=(
  cmake ninja-build g++ clang clang-tidy clang-format libclang-rt-14-dev
  libcli11-dev libtomlplusplus-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libgsl-dev libsundials-dev libxxhash-dev pkg-config
  gnuplot-nox python3 python3-vtk9 libomp-14-dev libopenmpi-dev openmpi-bin
  libtrilinos-zoltan-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  python3-matplotlib python3-nbformat python3-nbclient python3-ipykernel python3-pandas
  emscripten nodejs chromium
)
sudo_cmd=()
[[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# npm, where the node above did not bring its own (Debian's nodejs does not; NodeSource's does).
if ! command -v npm > /dev/null; then
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends npm
fi
# The browser explorer's npm packages (web/package-lock.json: the plotting library uPlot, and
# puppeteer-core for its test in Chromium), again whenever the lock file changed.
cd "$(dirname "$0")/.."
if [[ ! -f web/node_modules/.package-lock.json || web/package-lock.json -nt web/node_modules/.package-lock.json ]]; then
  npm ci --prefix web --no-audit --no-fund --loglevel=error
fi
echo "pendular dependencies installed"
