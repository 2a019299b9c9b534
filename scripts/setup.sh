#!/usr/bin/env bash
# Installs every Debian package revolvec needs to build, test and fuzz, and
# two npm packages: the browser test's playwright-core (pinned in
# tests/browser/package-lock.json, into tests/browser/node_modules) and the
# report's uPlot (pinned in evolution/report/web/package-lock.json).
#
# Idempotent and non-interactive: packages already present are not touched,
# and apt is only called when something is missing. Runs as root or through
# sudo. The list is the single place that names the project's dependencies;
# keep it in step with the find_package calls in CMakeLists.txt.
set -euo pipefail

packages=(
  # build
  cmake ninja-build g++ ccache binutils pkg-config
  # parser generator and runtime (uuid-dev is linked by the runtime but not a
  # dependency of its package)
  antlr4 libantlr4-runtime-dev uuid-dev
  # libraries used by the front end
  libfmt-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libdtl-dev
  # the JIT (links the shared libLLVM-16.so)
  llvm-16-dev
  # environments: MuJoCo 2.2.2 (its CMake target names libqhull_r's headers);
  # rendering offscreen on Mesa's llvmpipe (OSMesa), 2D drawing (Cairo),
  # video encoding (the ffmpeg program)
  libmujoco-dev libqhull-dev libosmesa6-dev libcairo2-dev ffmpeg
  # training: LibTorch (CPU) on OpenBLAS (the OpenMP build: without it torch
  # falls back to the reference BLAS, 20x slower); Eigen for acting
  libtorch-dev libopenblas0-openmp libeigen3-dev
  # the evolution loop: run database (SQLite), the LLM client (libcurl)
  libsqlite3-dev libcurl4-openssl-dev
  # tests (cpp-httplib: the fake OpenAI-compatible server of the evolution tests)
  doctest-dev libcpp-httplib-dev
  # fuzzing: clang with libFuzzer and the sanitizer runtimes
  clang-16 libfuzzer-16-dev libclang-rt-16-dev
  # distributed execution: a Slurm cluster (the slurm executor's tests bring
  # up a private single-node one: munge, slurmctld and slurmd started directly)
  slurmctld slurmd slurm-client munge
  # the Python package (pybind11, built against /usr/bin/python3) and the
  # benchmark baselines and Python tests (Debian's numpy and torch)
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-torch
  # the feedback page's browser test: Debian's Chromium, driven headless by
  # playwright-core (never a browser download)
  chromium
  # `revolvec report`: Graphviz lays out the lineage graph
  graphviz
)
# Node.js and npm run the browser test; machines that come with them (from
# another source) keep theirs.
command -v node >/dev/null || packages+=(nodejs)
command -v npm >/dev/null || packages+=(npm)

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# An npm folder's pinned package (its package.json and package-lock.json),
# installed unless node_modules already holds that version.
install_npm_folder() {
  local dir="$root/$1" package="$2" want have
  want="$(sed -n "s/.*\"$package\": \"\([0-9.]*\)\".*/\1/p" "$dir/package.json")"
  have="$(sed -n 's/.*"version": "\([0-9.]*\)".*/\1/p' "$dir/node_modules/$package/package.json" 2>/dev/null | head -1 || true)"
  if [ "$want" = "$have" ]; then
    echo "setup: $package $have present"
    return
  fi
  echo "setup: installing $package $want into $1/node_modules"
  (cd "$dir" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
}
# The browser tests' playwright-core, and uPlot, which the build inlines
# into `revolvec report`'s page (the build stops without it).
install_npm_packages() {
  install_npm_folder tests/browser playwright-core
  install_npm_folder evolution/report/web uplot
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  install_npm_packages
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then
    sudo_cmd=(sudo)
  else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2
    exit 2
  fi
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
install_npm_packages
