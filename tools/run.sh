#!/usr/bin/env bash
# Set-up, Release build, then fly the paper's four scenarios with the modified
# and the conventional APF into runs/, and write runs/summary.md.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target apfsim
mkdir -p runs
dirs=()
for s in scenarios/s1_wall.yaml scenarios/s2_small_obstacles.yaml scenarios/s3_cylinders.yaml scenarios/s4_maze.yaml; do
  [ -f "$s" ] || continue
  name=$(basename "$s" .yaml)
  build/apfsim compare "$s" --out "runs/$name" "$@"
  dirs+=("runs/$name")
done
tools/summarize_runs.sh "${dirs[@]}" > runs/summary.md
cat runs/summary.md
