#!/usr/bin/env bash
# Fuzzes the config loader: builds the libFuzzer target (clang, ASan + UBSan)
# in its own build directory and runs it for a bounded time on a copy of the
# seed corpus, so the checked-in corpus is never modified. Exits non-zero when
# the fuzzer finds a crash, a sanitizer report or an unexpected exception; the
# input that triggered it is left in build-fuzz/fuzz-artifacts/.
#
#   scripts/run-fuzz.sh                 # bounded run (FUZZ_RUNS, FUZZ_SECONDS)
#   scripts/run-fuzz.sh crash-file ...  # replay inputs (e.g. a saved artifact)
set -euo pipefail
cd "$(dirname "$0")/.."

build=${FUZZ_BUILD_DIR:-build-fuzz}
runs=${FUZZ_RUNS:-20000}
seconds=${FUZZ_SECONDS:-60}

mkdir -p "$build"
CC=clang CXX=clang++ cmake -S . -B "$build" -DSHZ_FUZZ=ON -DCMAKE_BUILD_TYPE=Debug >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }
cmake --build "$build" --target fuzz_config -j"$(nproc)"

if [ "$#" -gt 0 ]; then
  exec "$build/fuzz_config" "$@"
fi

corpus="$build/fuzz-corpus"
artifacts="$build/fuzz-artifacts"
rm -rf "$corpus"
mkdir -p "$corpus" "$artifacts"
cp tests/fuzz/corpus/* "$corpus/"

# -timeout: an input taking seconds is a hang worth reporting; -rss_limit_mb
# catches runaway allocation.
"$build/fuzz_config" "$corpus" \
  -runs="$runs" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -dict=tests/fuzz/config.dict -artifact_prefix="$artifacts/" -print_final_stats=1
echo "fuzz_config: no crashes in $runs runs / ${seconds}s"
