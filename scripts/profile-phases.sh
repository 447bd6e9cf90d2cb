#!/usr/bin/env bash
# Where a batch robot-step's time goes, per phase, for one SIMD path: the sampled profile
# behind the README's per-phase table for AVX-512 (valgrind's callgrind, which counts
# instructions for the AVX2 and portable columns, cannot run AVX-512 code).
#
#   bash scripts/profile-phases.sh avx512     # or avx2, portable
#
# Builds the sim bench with line tables for hexevo only, runs its profile mode
# (HEXEVO_BENCH=profile:PATH:1000: an evolved population evaluated 1000 times on one thread),
# samples it with `perf record -e cpu-clock` (a software clock: it works where the machine
# has no hardware counters), and gives each sample to a phase by its inline chain
# (scripts/phases.py: `addr2line -i`, phases by the comments that open them in
# src/sim/batch/kernel.rs, Lanes::step and its steps). Prints the share of samples per
# phase. Run it on an idle machine: samples are time, and another process's load changes
# what a phase costs.
set -euo pipefail
cd "$(dirname "$0")/.."
path=${1:?usage: bash scripts/profile-phases.sh avx512|avx2|portable}
command -v perf >/dev/null || { echo "profile-phases.sh: perf not found (Debian: apt-get install linux-perf)" >&2; exit 2; }
command -v addr2line >/dev/null || { echo "profile-phases.sh: addr2line not found (Debian: apt-get install binutils)" >&2; exit 2; }

cfg=(--config 'profile.bench.package.hexevo.debug="line-tables-only"')
cargo bench "${cfg[@]}" --bench sim --no-run
bin=$(cargo bench "${cfg[@]}" --bench sim --no-run --message-format=json 2>/dev/null |
  python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "sim" and m.get("executable"):
        print(m["executable"])')
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
HEXEVO_BENCH="profile:$path:1000" perf record -q -e cpu-clock -F 2999 -o "$out/perf.data" "$bin" --bench
perf script -i "$out/perf.data" -F ip,sym,symoff,dso --no-demangle 2>/dev/null |
  python3 scripts/phases.py "$bin" src/sim/batch/kernel.rs "$path"
