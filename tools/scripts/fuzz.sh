#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, -fsanitize=fuzzer,address,undefined, in
# build/fuzz, and runs each for a bounded time on a copy of its seed corpus.
#   tools/scripts/fuzz.sh                  every target, 60 s each
#   JALI_FUZZ_SECONDS=10 tools/scripts/fuzz.sh fuzz_ingest
# Exit code non-zero when a target finds a crash (the reproducer is left in build/fuzz/artifacts).
set -euo pipefail
cd "$(dirname "$0")/../.."

seconds=${JALI_FUZZ_SECONDS:-60}
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_osc_decode fuzz_ingest fuzz_retarget_map fuzz_phoneme_jsonl fuzz_textgrid)

cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DJALI_SANITIZE=address,undefined -DJALI_BUILD_FUZZERS=ON -DJALI_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link >/dev/null
cmake --build build/fuzz -j "$(nproc)" --target "${targets[@]}"

status=0
for t in "${targets[@]}"; do
  seeds=tests/fuzz/corpus/${t#fuzz_}
  work=build/fuzz/corpus/${t#fuzz_}
  mkdir -p "$work" build/fuzz/artifacts
  cp -n "$seeds"/* "$work"/ 2>/dev/null || true
  echo "=== fuzz: $t for ${seconds}s (seeds: $seeds)"
  # New inputs go to the work corpus, never into the repository's seeds.
  if ! "build/fuzz/tests/fuzz/$t" -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix=build/fuzz/artifacts/"$t"- "$work" 2>build/fuzz/"$t".log; then
    echo "fuzz: $t FAILED (see build/fuzz/$t.log and build/fuzz/artifacts)" >&2
    tail -40 build/fuzz/"$t".log >&2
    status=1
  else
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" build/fuzz/"$t".log || true
  fi
done
exit $status
