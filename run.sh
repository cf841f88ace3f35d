#!/usr/bin/env bash
# The one entry point: ./run.sh deps|build|test|sanitize|tsan|fuzz|demo|bench|format-check [args...]
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake ninja-build pkg-config g++ libeigen3-dev libceres-dev libopencv-dev libgtest-dev libgmock-dev
          libbenchmark-dev libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libtbb-dev libtinyxml2-dev
          libplplot-dev plplot-driver-cairo clang-format chromium libcpp-httplib-dev libopenmpi-dev openmpi-bin)
# Only for the libFuzzer targets (./run.sh fuzz): the normal build is gcc's.
FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)

install_missing() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]} > 0)); then
    echo "run.sh: installing ${missing[*]}" >&2
    local sudo=""
    [[ $(id -u) -ne 0 ]] && sudo="sudo"
    $sudo apt-get update -qq >/dev/null
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
}

deps() {
  local extra=()
  # node and npm (Debian 12: the nodejs package, node 20 with npm) bundle the viewer (viewer/).
  command -v node >/dev/null || extra+=(nodejs)
  command -v npm >/dev/null || extra+=(npm)
  install_missing "${PACKAGES[@]}" "${extra[@]}"
  viewer_deps
}

# The viewer's npm packages (three.js, esbuild, puppeteer-core for its test), exactly as the lock file says;
# reinstalled only when node_modules is missing or older than the lock file.
viewer_deps() {
  local lock=viewer/package-lock.json stamp=viewer/node_modules/.package-lock.json
  [[ -f $stamp && ! $stamp -ot $lock ]] && return 0
  echo "run.sh: installing the viewer's npm packages" >&2
  (cd viewer && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
}

build() {
  local preset=${1:-release}
  shift || true
  deps
  cmake --preset "$preset" -G Ninja >/dev/null
  cmake --build --preset "$preset" "$@"
}

# Sanitizer runs (docs/RELIABILITY.md). CI runs the subsets that fit its time: under AddressSanitizer +
# UndefinedBehaviorSanitizer the readers' and solvers' tests (core: every reader and the geometry; similarity;
# ik); under ThreadSanitizer every test whose code runs more than one thread: core/parallel.h's own, the job
# graph, the cost matrices and DTW, IK's chunks and the subject calibration's two starts, `mocap index build`
# and `mocap templates search` (their loops over clips), then `mocap detect` on rendered images (its loop over
# images) and a whole pipeline with its stages side by side (about four minutes under TSan). `all` runs the
# whole suite under ASan+UBSan, and under TSan adds the reconstruction's unit tests (single-threaded, with
# OpenCV's blob detection).
ASAN_TARGETS=(core_tests similarity_tests ik_tests)
ASAN_TESTS='^(core|similarity|ik)\.'
TSAN_TARGETS=(core_tests similarity_tests ik_tests apps_tests mocap)
TSAN_TESTS='^(core\.Parallel|core\.RunConcurrently|core\.JobGraph|similarity\.|ik\.|apps\.IndexCommand\.|apps\.TemplatesCommand\.)'
TSAN_CLI_TESTS='^cli\.(PipelineRunsATinySessionSideBySide|DetectFindsSimulatedBlobs)$'
TSAN_ALL_TARGETS=("${TSAN_TARGETS[@]}" reconstruct_tests)
TSAN_ALL_TESTS="$TSAN_TESTS|^reconstruct\.|$TSAN_CLI_TESTS"


run_tests() {
  build release
  ctest --preset release -j2 "$@"
  if [[ ${MOCAP_ASAN:-0} == 1 ]]; then
    build asan
    ctest --preset asan -j2 -LE integration "$@"
  fi
}

case "${1:-}" in
  deps) deps ;;
  build) shift; build "${1:-release}" ;;
  test) shift; run_tests "$@" ;;
  sanitize)
    shift
    if [[ ${1:-} == all ]]; then
      shift; build asan; ctest --preset asan -j2 "$@"
    else
      build asan --target "${ASAN_TARGETS[@]}"; ctest --preset asan -j2 -LE integration -R "$ASAN_TESTS" "$@"
    fi ;;
  tsan)
    shift
    if [[ ${1:-} == all ]]; then
      shift; build tsan --target "${TSAN_ALL_TARGETS[@]}"; ctest --preset tsan -j2 -R "$TSAN_ALL_TESTS" "$@"
    else
      build tsan --target "${TSAN_TARGETS[@]}"; ctest --preset tsan -j2 -LE integration -R "$TSAN_TESTS" "$@"
      ctest --preset tsan -j2 -R "$TSAN_CLI_TESTS" "$@"
    fi ;;
  demo)
    shift; build release >/dev/null
    exec build/release/bin/mocap demo "$@" ;;
  bench)
    shift; build release >/dev/null
    exec build/release/bin/mocap bench all "$@" ;;
  fuzz)
    # Builds the reader libraries and the fuzz targets with clang (build/fuzz), then runs each target for
    # SECONDS (default 30: 16 targets two at a time, about 4 minutes), see tools/fuzz.sh.
    shift
    install_missing "${PACKAGES[@]}" "${FUZZ_PACKAGES[@]}"
    cmake --preset fuzz -G Ninja >/dev/null
    cmake --build --preset fuzz
    exec tools/fuzz.sh "$@" ;;
  format-check)
    deps
    base=$(git merge-base HEAD origin/main 2>/dev/null || git rev-list --max-parents=0 HEAD | tail -n1)
    files=$( { git diff --name-only "$base"; git diff --name-only; git ls-files -o --exclude-standard; } |
             sort -u | grep -E '\.(h|cc)$' || true)
    status=0
    for f in $files; do
      [[ -f $f ]] || continue
      clang-format --dry-run --Werror "$f" || status=1
    done
    exit $status ;;
  *)
    echo "usage: ./run.sh deps|build [preset]|test [ctest args]|sanitize [all]|tsan [all]|fuzz [seconds]|demo [args]|bench [args]|format-check" >&2
    exit 2 ;;
esac
