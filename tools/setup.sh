#!/usr/bin/env bash
# Installs every Debian package apfsim needs to build, test and run, then
# the npm packages of package-lock.json into node_modules/ (three.js and
# esbuild for the replay page, puppeteer-core for its browser test).
# Idempotent: packages already installed are skipped; nothing is downloaded
# when everything is present.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev            # core / planning / control
  libbullet-dev            # sim: physics and rayTest
  liburdfdom-dev           # sim: URDF parsing
  libassimp-dev            # sim + render: meshes
  libpcl-dev               # perception: reference Euclidean clustering
  libembree-dev            # sim: fast LiDAR ray casting
  libosmesa6-dev           # render: offscreen GL
  libcairo2-dev            # render: 2D plots
  libpng-dev               # render: PNG output
  fonts-dejavu-core        # render: plot labels (cairo "DejaVu Sans")
  libyaml-cpp-dev          # scenario files
  nlohmann-json3-dev       # app: summary.json and the other JSON documents
  libcli11-dev             # app: the command line (CLI11, header-only)
  libfmt-dev               # app: numbers, messages and output lines
  clang libclang-rt-14-dev # tools/fuzz.sh: libFuzzer
  slurm-wlm munge          # tools/slurm_test.sh: the README's job array on a private Slurm
  python3 python3-dev pybind11-dev  # src/python: the apfsim module, for Debian's /usr/bin/python3
  python3-numpy python3-pytest      # the module's arrays; tests/python
  python3-matplotlib       # examples/python: figures
  chromium                 # tests/browser: the replay page in headless Chromium
  libgtest-dev libgmock-dev
  libbenchmark-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node.js and npm: the machine's own when it has them (this project's
# machines ship Node 20 with npm); otherwise Debian's nodejs and npm.
if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
  missing+=(nodejs npm)
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "setup: done"
fi

# npm ci when node_modules/ was not installed from this package-lock.json
# (a stamp of the lock's sha256 is kept in node_modules/). With
# PUPPETEER_SKIP_DOWNLOAD the test drives Debian's /usr/bin/chromium, never
# a downloaded browser.
cd "$(dirname "${BASH_SOURCE[0]}")/.."
lock_sum="$(sha256sum package-lock.json | cut -d' ' -f1)"
if [ "$(cat node_modules/.apfsim-lock.sha256 2>/dev/null)" != "$lock_sum" ]; then
  echo "setup: npm ci (package-lock.json)"
  PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error
  echo "$lock_sum" > node_modules/.apfsim-lock.sha256
else
  echo "setup: node_modules/ is package-lock.json's"
fi
