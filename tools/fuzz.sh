#!/usr/bin/env bash
# Fuzzes the scenario loader with libFuzzer (clang, ASan + UBSan).
#
#   tools/fuzz.sh [SECONDS]      default 60
#
# Configures a separate clang build dir (build-fuzz), builds fuzz_scenario
# only, seeds a scratch corpus with tests/bad_inputs/*.yaml,
# scenarios/*.yaml and tests/fuzz/seeds/*.yaml and runs the fuzzer for
# SECONDS. Exits non-zero when the
# fuzzer finds a crash, leak, timeout, UB or a broken loader contract; the
# input that triggered it is left in build-fuzz/fuzz-run/artifacts/.
#
# Environment (optional):
#   APFSIM_FUZZ_SOURCE_DIR  CMake source dir to configure (default: the repo)
#   APFSIM_FUZZ_BUILD_DIR   build dir (default: <repo>/build-fuzz)
#   APFSIM_FUZZ_JOBS        build parallelism (default: 2)
#   APFSIM_FUZZ_ARGS        extra libFuzzer flags (e.g. "-jobs=2 -workers=2")
#   APFSIM_FUZZ_TIMEOUT     seconds one input may take (default 30; see below)
set -euo pipefail

seconds="${1:-60}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -eq 0 ]; then
  echo "usage: tools/fuzz.sh [SECONDS]  (a positive whole number, default 60)" >&2
  exit 2
fi
for tool in clang clang++ cmake; do
  command -v "$tool" > /dev/null || { echo "fuzz.sh: $tool not found" >&2; exit 2; }
done

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
src="${APFSIM_FUZZ_SOURCE_DIR:-$repo}"
build="${APFSIM_FUZZ_BUILD_DIR:-$repo/build-fuzz}"
jobs="${APFSIM_FUZZ_JOBS:-2}"
generator=()
if command -v ninja > /dev/null && [ ! -f "$build/CMakeCache.txt" ]; then generator=(-G Ninja); fi
mkdir -p "$build"

# Instrument every library in this build dir for coverage and sanitizers;
# fuzz_scenario itself adds -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt).
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
CC=clang CXX=clang++ cmake -S "$src" -B "$build" "${generator[@]}" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DAPFSIM_FUZZ=ON -DAPFSIM_BUILD_TESTS=OFF > "$build/configure.log" 2>&1 || {
  cat "$build/configure.log" >&2
  exit 2
}
cmake --build "$build" --target fuzz_scenario -j "$jobs"
fuzzer="$(find "$build" -name fuzz_scenario -type f -perm -u+x | head -n 1)"
[ -n "$fuzzer" ] || { echo "fuzz.sh: fuzz_scenario was not built (is the compiler clang?)" >&2; exit 2; }

# Scratch corpus: kept between runs (it grows with what the fuzzer learns),
# reseeded every run. The bad inputs name their helper files relative to
# tests/bad_inputs; the fuzzer's virtual file is scenarios/fuzz_input.yaml.
run="$build/fuzz-run"
mkdir -p "$run/corpus" "$run/seeds" "$run/artifacts"
rm -f "$run/seeds/"*
cp "$repo"/tests/bad_inputs/*.yaml "$run/seeds/"
sed -i 's#files/#../tests/bad_inputs/files/#g' "$run/seeds/"*.yaml
cp "$repo"/scenarios/*.yaml "$run/seeds/" 2> /dev/null || true
cp "$repo"/tests/fuzz/seeds/*.yaml "$run/seeds/"

# Per-input time limit (a hang). The loader's work bounds keep any input
# under a second in a Release build (tools/bad_input_times.sh checks the
# corpus), but this build is instrumented (ASan + UBSan + coverage) and about
# 20x slower: tests/bad_inputs/095_random_too_much_work.yaml, which runs into
# the random-world work bound, takes 0.5 s in Release and 10 s here.
timeout="${APFSIM_FUZZ_TIMEOUT:-30}"

echo "fuzz.sh: running $fuzzer for ${seconds} s (corpus $run/corpus)"
status=0
# shellcheck disable=SC2086
"$fuzzer" "$run/corpus" "$run/seeds" \
  -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2048 -max_len=8192 \
  -dict="$repo/tests/fuzz/scenario.dict" -artifact_prefix="$run/artifacts/" \
  -print_final_stats=1 ${APFSIM_FUZZ_ARGS:-} || status=$?
if [ "$status" -ne 0 ]; then
  echo "fuzz.sh: the fuzzer found a problem (exit $status); reproducer in $run/artifacts/" >&2
  exit 1
fi
echo "fuzz.sh: no findings in ${seconds} s"
