#!/usr/bin/env bash
# Builds the capture reader's libFuzzer target with clang (captures/fuzz/) and runs it for a
# short, fixed time starting from the damaged-capture corpus. Fails when the fuzzer finds an
# input that crashes, hangs or trips AddressSanitizer/UBSan; the input is kept in
# WORK_DIR/artifacts/ (replay it with WORK_DIR/build/capture_fuzzer FILE).
# Usage: run_capture_fuzz.sh SOURCE_DIR WORK_DIR [SECONDS]
set -euo pipefail
source_dir=$1
work_dir=$2
seconds=${3:-20}

command -v clang++ >/dev/null || { echo "run_capture_fuzz: clang++ is missing (bash .ci/install-deps installs it)" >&2; exit 1; }
mkdir -p "$work_dir"
if [ ! -f "$work_dir/build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$source_dir/captures/fuzz" -B "$work_dir/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$work_dir/build" -j "$(nproc)" >/dev/null

# The fuzzer adds inputs to its corpus directory: give it a copy, not the committed one.
# fuzz-regressions/ holds inputs that once failed, so they are retried on every run.
corpus="$work_dir/corpus"
rm -rf "$corpus"
mkdir -p "$corpus" "$work_dir/artifacts"
cp "$source_dir"/tests/data/captures/damaged/*.capture "$source_dir"/tests/data/captures/small-valid.capture \
  "$source_dir"/tests/data/captures/fuzz-regressions/* "$corpus/"
cd "$work_dir"
# -timeout is generous: CI runs this beside the GPU tests on two cores.
./build/capture_fuzzer -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -max_len=200000 \
  -artifact_prefix="$work_dir/artifacts/" -print_final_stats=1 "$corpus"
