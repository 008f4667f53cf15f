#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, HOLOTRACK_BUILD_FUZZERS=ON, in build-fuzz/) and runs each for N seconds
# (default 60) on a copy of its seed corpus in fuzz/corpus/<target>/ (new inputs go to build-fuzz/corpus/, the
# repository's corpus is not changed). A crash stops the script with libFuzzer's report and the input
# (build-fuzz/crash-*); docs/reliability.md says how to turn one into a regression test.
#   scripts/fuzz.sh [SECONDS] [urdf|scenario ...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ "${#targets[@]}" -gt 0 ] || targets=(urdf scenario)
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DHOLOTRACK_BUILD_FUZZERS=ON \
  -DHOLOTRACK_BUILD_TESTS=OFF -DHOLOTRACK_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-fuzz -j2 $(printf -- '--target fuzz_%s ' "${targets[@]}")
for target in "${targets[@]}"; do
  work="build-fuzz/corpus/$target"
  mkdir -p "$work"
  cp -n fuzz/corpus/"$target"/* "$work"/
  echo "+ fuzz_$target for $seconds s"
  (cd build-fuzz && ASAN_OPTIONS=detect_leaks=1 ./fuzz/fuzz_"$target" -max_total_time="$seconds" -print_final_stats=1 \
    -max_len=16384 -timeout=10 "corpus/$target" 2>&1 | tee "fuzz_$target.log" | grep -E "^(#[0-9]+ +(DONE|INITED)|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)")
done
