#!/usr/bin/env bash
# sectornav set-up: installs the Debian packages the project needs (only those
# missing), configures and builds, then optionally runs something.
#
#   ./setup.sh            install what is missing and build (release preset)
#   ./setup.sh run        ... then run the main job on the default scenario (writes out/)
#   ./setup.sh test       install, build the default preset and run the whole test suite
#
# Idempotent and non-interactive; runs `apt-get update` only when a needed
# package has no install candidate. Needs root or sudo only to install.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  cmake ninja-build g++ ccache clang-format python3
  clang libclang-rt-14-dev
  libcgal-dev libbox2d-dev libgmp-dev libmpfr-dev libboost-dev
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libompl-dev libboost-filesystem-dev libboost-serialization-dev libgoogle-perftools-dev
  libopencv-dev python3-matplotlib
  libgtest-dev libgmock-dev libbenchmark-dev
  parallel
)

mode="${1:-build}"
case "$mode" in build | run | test) ;; *)
  echo "usage: $0 [build|run|test]" >&2
  exit 2
  ;;
esac

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=()
for p in "${PACKAGES[@]}"; do installed "$p" || missing+=("$p"); done
if ((${#missing[@]})); then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  need_update=0
  for p in "${missing[@]}"; do
    cand=$(apt-cache policy "$p" 2>/dev/null | awk '/Candidate:/ {print $2}')
    if [ -z "$cand" ] || [ "$cand" = "(none)" ]; then need_update=1; fi
  done
  if ((need_update)); then $sudo apt-get update -q; fi
  echo "setup: installing ${missing[*]}"
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc)
if [ "$mode" = test ]; then
  cmake --preset default >/dev/null
  cmake --build --preset default -j "$jobs"
  exec ctest --preset default -j "$jobs"
fi

cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"
if [ "$mode" = run ]; then
  # The main job: the lab scenario end to end, with its video, final frame,
  # run record and summary in out/ (and the lab's sectors beside them).
  mkdir -p out
  ./build/release/tools/sectornav sectors scenarios/paper_lab.yaml \
    --png out/paper_lab_sectors.png --geojson out/paper_lab_sectors.geojson \
    --json out/paper_lab_sectors.json >/dev/null
  ./build/release/tools/sectornav run scenarios/paper_lab.yaml \
    --video out/paper_lab_run.mp4 --png out/paper_lab_run.png --json out/paper_lab_run.json \
    | tee out/paper_lab_summary.txt
  exit "${PIPESTATUS[0]}"
fi
