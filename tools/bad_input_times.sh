#!/usr/bin/env bash
# Times `apfsim run` on every file of the bad-input corpus and checks the
# contract of each: exit code 2, one line on stderr, no run directory, and
# the time (the target is under 1 s each). Prints one line per file and the
# slowest. Speed is shown here, not asserted in unit tests.
#   tools/bad_input_times.sh [BUILD_DIR]     (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
exe="${1:-build}/apfsim"
[ -x "$exe" ] || { echo "bad_input_times.sh: no $exe (build first)" >&2; exit 2; }
out=$(mktemp -d)
worst=0; worst_file=""; fails=0
for f in tests/bad_inputs/*.yaml; do
  start=$(date +%s.%N)
  set +e
  "$exe" run "$f" --out "$out/run" --no-render 2> "$out/err" > /dev/null
  rc=$?
  set -e
  t=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }')
  lines=$(wc -l < "$out/err")
  ok="ok"
  if [ "$rc" != 2 ] || [ "$lines" != 1 ] || [ -e "$out/run" ]; then ok="FAIL(rc=$rc lines=$lines)"; fails=$((fails + 1)); fi
  printf '%6.3f s  %s  %s\n' "$t" "$ok" "$f"
  if awk -v t="$t" -v w="$worst" 'BEGIN { exit !(t > w) }'; then worst=$t; worst_file=$f; fi
  rm -rf "$out/run"
done
printf 'slowest: %.3f s (%s); contract failures: %d\n' "$worst" "$worst_file" "$fails"
rm -rf "$out"
[ "$fails" = 0 ]
