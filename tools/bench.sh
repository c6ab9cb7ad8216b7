#!/usr/bin/env bash
# One benchmark table: tools/bench.sh [BUILD_DIR]
# Builds Release into BUILD_DIR (default build/) and prints, from one run on
# this machine, each stage beside its library anchor measured in the same
# process (Google Benchmark), the whole loop's real-time factor for S1-S4
# with both methods, batch throughput with --jobs 1 and 2, and the resident
# memory of a 10,000 s mission, as a Markdown table (tools/bench_table.py).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
tools/setup.sh >/dev/null
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" >/dev/null
exec /usr/bin/python3 tools/bench_table.py "$build"
