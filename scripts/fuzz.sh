#!/usr/bin/env bash
# Coverage-guided fuzzing of every um2as reader (cargo-fuzz + libFuzzer); see fuzz/README.md.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET]   run every target that long (default 30 s)
#   scripts/fuzz.sh --ci                   about 10 s per target; exit 1 on any crash
#   scripts/fuzz.sh --seeds [SECONDS]      regenerate fuzz/corpus/ from the writers first
#   scripts/fuzz.sh --runs N [--targets a,b] [--no-asan]
#                                          each target (or those named) until N executions;
#                                          --no-asan builds without AddressSanitizer (safe Rust
#                                          gains little from it, and runs 2-3 times faster)
#
# Prints one line per target: executions, seconds, crashes. Exits 1 if any target crashed,
# hung or ran out of memory; the input is then in fuzz/artifacts/<target>/.
#
# libFuzzer needs nightly compiler flags: on a stable toolchain RUSTC_BOOTSTRAP=1 unlocks
# them. Only one fuzzer runs at a time (the CI machines have 2 cores). New inputs go to
# fuzz/target/corpus/<target>/ (ignored by git); the committed seeds in fuzz/corpus/ stay as
# generated. The C3D target also starts from the c3d.org Sample01 files when their folder
# exists (C3D_SAMPLES, default /work/shared/data/c3d-sample01); they are read in place, never
# copied into the repository.
set -euo pipefail

secs=30
seeds=0
runs=""
targets=""
sanitizer=()
while [ $# -gt 0 ]; do
    case "$1" in
        --ci) secs=10 ;;
        --seeds) seeds=1 ;;
        --runs) runs="$2"; shift ;;
        --targets) targets="${2//,/ }"; shift ;;
        --no-asan) sanitizer=(-s none) ;;
        -h | --help) sed -n '2,20p' "$0"; exit 0 ;;
        *[!0-9]* | '') echo "usage: $0 [--ci] [--seeds] [--runs N] [--targets a,b] [--no-asan] [SECONDS_PER_TARGET]" >&2; exit 2 ;;
        *) secs=$1 ;;
    esac
    shift
done

cd "$(dirname "$0")/../fuzz"
export RUSTC_BOOTSTRAP=1
samples=${C3D_SAMPLES:-/work/shared/data/c3d-sample01}

if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked
fi
if [ "$seeds" = 1 ] || [ ! -d corpus ]; then
    cargo run --release --example make_corpus
fi
cargo fuzz build -O "${sanitizer[@]}"

mkdir -p target/fuzz-logs
failed=0
for t in ${targets:-$(cargo fuzz list)}; do
    mkdir -p "target/corpus/$t" "corpus/$t"
    dirs=("target/corpus/$t" "corpus/$t")
    opts=(-max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 -print_final_stats=1)
    if [ -n "$runs" ]; then
        opts=(-runs="$runs" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 -print_final_stats=1)
    fi
    if [ "$t" = c3d ]; then
        # Sample01 files are 150-300 KB; their header and parameters fit in the first 16 KB.
        opts+=(-max_len=16384)
        [ -d "$samples" ] && dirs+=("$samples")
    fi
    log="target/fuzz-logs/$t.log"
    start=$(date +%s)
    rc=0
    cargo fuzz run -O "${sanitizer[@]}" "$t" "${dirs[@]}" -- "${opts[@]}" >"$log" 2>&1 || rc=$?
    took=$(($(date +%s) - start))
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    if [ "$rc" = 0 ]; then
        crashes=0
    else
        crashes=1 # libFuzzer stops at the first crash
        failed=1
    fi
    printf '%-22s executions %12s  seconds %5s  crashes %s\n' "$t" "${execs:-?}" "$took" "$crashes"
    if [ "$rc" != 0 ]; then
        grep -E '^(==[0-9]+==|thread .* panicked|SUMMARY|artifact_prefix|Test unit written)' "$log" | head -8 | sed 's/^/    /'
    fi
done
exit "$failed"
