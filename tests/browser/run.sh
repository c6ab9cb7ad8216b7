#!/usr/bin/env bash
# The replay pages in a real browser (ctest Browser.ReplayPagesInHeadlessChromium):
#   tests/browser/run.sh [BUILD_DIR]     default build/
# Writes the pages the issue names into BUILD_DIR/browser/pages (S1 compare
# and S4 modified with --save-clouds, a 4-run batch with --render), then
# drives them in Debian's headless Chromium (viewer_test.mjs, puppeteer-core)
# and leaves its screenshots in BUILD_DIR/browser/shots for a person to look
# at. Exit 77 (ctest: skipped) where Chromium or node_modules/ is missing.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(cd "${1:-$repo/build}" && pwd)"
apfsim="$build/apfsim"

[ -x /usr/bin/chromium ] || { echo "skipped: /usr/bin/chromium is not installed (tools/setup.sh installs it)"; exit 77; }
[ -d "$repo/node_modules/puppeteer-core" ] || { echo "skipped: node_modules/puppeteer-core is missing (tools/setup.sh runs npm ci)"; exit 77; }
command -v node > /dev/null || { echo "skipped: node is not installed"; exit 77; }
[ -x "$apfsim" ] || { echo "run.sh: $apfsim not found (build first)" >&2; exit 2; }

out="$build/browser"
rm -rf "$out/pages" "$out/shots"
mkdir -p "$out/pages" "$out/shots"
cd "$repo"
"$apfsim" compare scenarios/s1_wall.yaml --out "$out/pages/s1_compare" --save-clouds --image-size 640x480
"$apfsim" run scenarios/s4_maze.yaml --out "$out/pages/s4_modified" --save-clouds --image-size 640x480
"$apfsim" batch scenarios/s1_wall.yaml scenarios/s3_cylinders.yaml --methods modified,conventional --seeds 1 \
  --out "$out/pages/batch" --render --image-size 320x240 --quiet
for page in "$out/pages/s1_compare/replay.html" "$out/pages/s4_modified/replay.html" "$out/pages/batch/report.html"; do
  echo "page $(stat -c %s "$page") bytes: ${page#"$out/pages/"}"
done
node tests/browser/viewer_test.mjs --run "$out/pages/s4_modified" --compare "$out/pages/s1_compare" \
  --batch "$out/pages/batch" --shots "$out/shots"
