#!/usr/bin/env bash
# A long random-engine run of every fuzz target (tests/fuzz/), release build, one thread, niced:
# the run issue 17 asks for before it is resolved. Usage: scripts/fuzz-long.sh [SCALE], where
# SCALE multiplies the per-target execution counts below (default 1: 10^7 executions in all).
# Each target's log is in target/fuzz-long/; the script prints bolero's count of random inputs run.
set -euo pipefail
cd "$(dirname "$0")/.."
scale=${1:-1}
mkdir -p target/fuzz-long

# Executions per target: the parsers are cheap, a plan or a Clarabel solve is not.
targets=(
    "parsers::scenario_toml 2500000"
    "parsers::scenario_json 2500000"
    "parsers::ccsds_bytes 2500000"
    "parsers::ccsds_mutations 1000000"
    "planner::plan_arbitrary 1000000"
    "solver::solve_impulses_arbitrary 300000"
    "parsers::scenario_mutations 200000"
)

cargo test --release --test fuzz --no-run
for entry in "${targets[@]}"; do
    read -r name count <<<"$entry"
    count=$((count * scale))
    log="target/fuzz-long/${name//::/__}.log"
    start=$(date +%s)
    # The counts bound the run; the time limit only has to exceed it.
    BOLERO_RANDOM_ITERATIONS=$count BOLERO_RANDOM_TEST_TIME_MS=86400000 \
        nice -n 19 cargo test --release --test fuzz -- --exact "$name" --nocapture \
        --test-threads=1 >"$log" 2>&1 || echo "FAILED: $name (see $log)"
    # bolero's summary: inputs run and why it stopped (a failure stops a target early).
    summary=$(grep -oE 'rng inputs: [0-9]+( \| exit reason: [^|]*)?' "$log" | tail -1)
    echo "$name: ${summary:-no summary} in $(( $(date +%s) - start )) s"
done
