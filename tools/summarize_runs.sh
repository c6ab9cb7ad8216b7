#!/usr/bin/env bash
# Prints a Markdown table of every run under DIR... (default runs/): scenario,
# method, status, time to goal, path length, minimum clearance and APF active
# time, read from each run's summary.json (one key per line, as apfsim writes it).
set -euo pipefail
dirs=("$@")
[ ${#dirs[@]} -gt 0 ] || dirs=(runs)
field() { sed -n "s/^  \"$2\": \(.*\),\{0,1\}$/\1/p" "$1" | head -n1 | sed 's/,$//; s/^"//; s/"$//'; }
num() { case "$1" in null|"") echo "-" ;; *) printf '%.2f' "$1" ;; esac; }
echo "| scenario | method | status | time to goal [s] | planned [s] | path length [m] | min clearance [m] | APF active [s] | oscillation | returned to trajectory |"
echo "|---|---|---|---|---|---|---|---|---|---|"
find "${dirs[@]}" -name summary.json | sort | while read -r f; do
  echo "| $(field "$f" scenario) | $(field "$f" method) | $(field "$f" status) | $(num "$(field "$f" time_to_goal_s)") | $(num "$(field "$f" planned_duration_s)") | $(num "$(field "$f" path_length_m)") | $(num "$(field "$f" min_clearance_m)") | $(num "$(field "$f" apf_active_s)") | $(field "$f" oscillation) | $(field "$f" returned_to_trajectory) |"
done
