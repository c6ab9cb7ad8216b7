#!/usr/bin/env bash
# Set-up, build and run every test: tools/test.sh [--sanitize]
#   --sanitize   build with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize=0
for a in "$@"; do
  case "$a" in
    --sanitize) sanitize=1 ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "tools/test.sh: unknown argument $a" >&2; exit 2 ;;
  esac
done

tools/setup.sh
jobs=$(nproc)
if [ "$sanitize" = 1 ]; then
  build=build-asan
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAPFSIM_SANITIZE=ON >/dev/null
else
  build=build
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" -j"$jobs"
cd "$build"
ctest --output-on-failure -j"$jobs" --timeout 900
