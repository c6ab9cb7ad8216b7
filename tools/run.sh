#!/usr/bin/env bash
# Set-up, Release build, then fly the paper's five scenarios (S1-S4 and the
# experiment S5) with the modified and the conventional APF into runs/, write
# runs/summary.md, and end with the reproduction study (apfsim reproduce:
# S1-S5 x both methods x seeds 1-10 with sensor noise) in runs/reproduction/,
# printing its claims table.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target apfsim
mkdir -p runs
dirs=()
for s in scenarios/s1_wall.yaml scenarios/s2_small_obstacles.yaml scenarios/s3_cylinders.yaml scenarios/s4_maze.yaml scenarios/s5_experiment.yaml; do
  [ -f "$s" ] || continue
  name=$(basename "$s" .yaml)
  build/apfsim compare "$s" --out "runs/$name" "$@"
  dirs+=("runs/$name")
done
tools/summarize_runs.sh "${dirs[@]}" > runs/summary.md
cat runs/summary.md
echo
build/apfsim reproduce --out runs/reproduction --quiet
