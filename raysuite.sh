#!/usr/bin/env bash
# RaySuite entry point: installs what is missing, builds, then runs the demo,
# the tests or the benchmarks. See README.md.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
BUILD_DIR="${RAYSUITE_BUILD_DIR:-$ROOT/build}"
JOBS="${RAYSUITE_JOBS:-$(nproc)}"

# Debian bookworm packages. paraview-dev does not pull every -dev package its
# CMake configuration looks for: the Qt, codec and geometry ones below are
# needed by find_package(ParaView). Never add python3-vtk9: it removes
# python3-paraview and pvpython.
PACKAGES=(
  paraview paraview-dev python3-paraview
  libembree-dev libtbb-dev libhdf5-openmpi-dev hdf5-tools
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev libyuv-dev ffmpeg
  chromium chromium-driver clang clang-format libclang-rt-14-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  openmpi-bin libopenmpi-dev python3-mpi4py
  xvfb xauth python3-numpy python3-matplotlib python3-skimage python3-dev
  cmake g++ make pkg-config
  qtbase5-dev qttools5-dev qtxmlpatterns5-dev-tools libqt5svg5-dev
  libqt5x11extras5-dev libqt5opengl5-dev
  libutfcpp-dev libdouble-conversion-dev libtheora-dev libnetcdf-dev
  libxml2-dev liblzma-dev liblz4-dev libjpeg-dev libglew-dev libgl2ps-dev
  libgdal-dev libfreetype-dev libexpat1-dev libboost-dev libtiff-dev
  libpng-dev zlib1g-dev libx11-dev libgl-dev libeigen3-dev
)

log() { printf '[raysuite] %s\n' "$*" >&2; }

install_dependencies() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    log "all ${#PACKAGES[@]} packages present"
    return
  fi
  log "installing ${#missing[@]} missing packages: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

build() {
  log "configuring and building in $BUILD_DIR"
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

plugin_dir() {
  echo "$BUILD_DIR/lib/paraview-5.11/plugins"
}

cmd_demo() {
  local out="${1:-$ROOT/demo-output}"
  install_dependencies
  build
  mkdir -p "$out"
  log "running the demo pipeline in pvbatch, output in $out"
  RAYSUITE_PLUGIN_DIR="$(plugin_dir)" xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" pvbatch \
    "$ROOT/Testing/Demo/raysuite_demo.py" \
    --input "$ROOT/Data/Particles/dam_break_frame_23_24389_particles.vtk" \
    --output "$out"
  log "streaming the dam break as H.264 to the native client and to headless Chromium"
  RAYSUITE_PLUGIN_DIR="$(plugin_dir)" /usr/bin/python3 "$ROOT/Testing/Demo/video_demo.py" \
    "$ROOT/Data/Particles/dam_break_frame_23_24389_particles.vtk" "$out" "$BUILD_DIR/bin/raysuite-video-client"
  log "demo done: pictures and files are in $out"
}

cmd_test() {
  install_dependencies
  build
  log "running the test suite"
  (cd "$BUILD_DIR" && ctest --output-on-failure --timeout 600 "$@")
}

cmd_bench() {
  install_dependencies
  build
  local out="$ROOT/Documentation/Benchmarks"
  local runs="${RAYSUITE_BENCH_RUNS:-3}"
  # Published figures come from one clean revision: refuse uncommitted
  # changes (the result folder itself aside) unless RAYSUITE_BENCH_ALLOW_DIRTY=1,
  # which marks every result DIRTY.
  local dirty_flag=()
  if git -C "$ROOT" rev-parse HEAD >/dev/null 2>&1; then
    local changed
    changed="$(git -C "$ROOT" status --porcelain --untracked-files=no -- . ':!Documentation/Benchmarks')"
    if [ -n "$changed" ]; then
      if [ "${RAYSUITE_BENCH_ALLOW_DIRTY:-0}" = 1 ]; then
        log "WARNING: uncommitted changes; every result is marked DIRTY"
        dirty_flag=(--allow-dirty)
      else
        log "uncommitted changes (commit them, or RAYSUITE_BENCH_ALLOW_DIRTY=1 to mark the results DIRTY):"
        printf '%s\n' "$changed" >&2
        exit 2
      fi
    fi
    log "benchmarks at revision $(git -C "$ROOT" describe --always --dirty)"
  fi
  mkdir -p "$out" "$BUILD_DIR/bench-data"
  log "core benchmarks (Google Benchmark, median of $runs), not part of the test suite"
  "$BUILD_DIR/bin/RaySuiteFluidSurfaceBenchmarks" --benchmark_repetitions="$runs" \
    --benchmark_report_aggregates_only=true "$@" | tee "$out/core_benchmarks.txt"
  for n in 10000 100000 1000000 10000000; do
    [ -f "$BUILD_DIR/bench-data/particles_$n.vtp" ] || /usr/bin/python3 "$ROOT/Data/generate_particles.py" \
      --count "$n" --seed 1 --output "$BUILD_DIR/bench-data/particles_$n.vtp"
  done
  log "whole-pipeline benchmarks (pvbatch, median of $runs)"
  # Every spec runs, whatever an earlier one did; the failures are listed at the end.
  # --plot is passed to all: specs without plot.x write no plot.
  local failed=()
  for spec in "$ROOT"/Testing/Benchmarks/*.json; do
    local name
    name="$(basename "$spec" .json)"
    RAYSUITE_PLUGIN_DIR="$(plugin_dir)" RAYSUITE_BENCH_DATA="$BUILD_DIR/bench-data" \
      /usr/bin/python3 "$ROOT/Testing/Tools/run_benchmarks.py" "$spec" --runs "$runs" "${dirty_flag[@]}" \
      --markdown "$out/$name.md" --json "$out/$name.json" --plot "$out/$name.png" || failed+=("$name")
  done
  log "video delivery benchmarks (codec sweep, pipeline, tiles; ParaView's compressors in the same run)"
  /usr/bin/python3 "$ROOT/Testing/Benchmarks/video_benchmark.py" "$BUILD_DIR" "$out" --runs "$runs" || failed+=(video_benchmark)
  if [ "${#failed[@]}" -gt 0 ]; then
    log "failed: ${failed[*]}"
    exit 1
  fi
}

case "${1:-}" in
  demo) shift; cmd_demo "$@" ;;
  test) shift; cmd_test "$@" ;;
  bench) shift; cmd_bench "$@" ;;
  deps) install_dependencies ;;
  build) install_dependencies; build ;;
  *)
    echo "usage: $0 demo [OUTPUT_DIR] | test [CTEST_ARGS] | bench | build | deps" >&2
    exit 2 ;;
esac
