#!/usr/bin/env bash
# The README's test command: installs what the build and tests need, starts the services the
# device tests use (a JACK server with the dummy driver), builds, and runs every suite.
#   tools/scripts/test.sh            default build + AddressSanitizer/UBSan build + ThreadSanitizer build
#   JALI_TEST_PRESETS="default" tools/scripts/test.sh   only the listed presets
#   JALI_FUZZ_SECONDS=0 tools/scripts/test.sh            skip the bounded libFuzzer runs (default 30 s each)
set -euo pipefail
cd "$(dirname "$0")/../.."

tools/scripts/install-deps.sh

presets=${JALI_TEST_PRESETS:-"default asan tsan"}
# Leaks inside third-party libraries we cannot fix (see the file) must not hide ours.
export LSAN_OPTIONS="suppressions=$PWD/tools/scripts/lsan.supp:print_suppressions=0"
jobs=$(nproc)

# A real JACK server (dummy driver: no sound card needed) for the audio-device tests, a fresh
# one for each suite: a server that had run through one suite and the next build was once seen
# (in CI) losing half of a player client's periods with no xrun reported, failing
# the capture tests until it was restarted. Its log: build/jackd-<preset>.log.
source tools/scripts/jack-dummy.sh

status=0
passed=0
failed=0
for preset in $presets; do
  echo "=== build: $preset"
  cmake --preset "$preset" >/dev/null
  # TSan only runs the tests labelled tsan (tests/CMakeLists.txt: the suites that start threads
  # and the CLI tests tagged [tsan]); it is slow and the pure suites are single-threaded. Build
  # just those suites and the CLI they run.
  targets=()
  [ "$preset" = tsan ] && targets=(--target jali rt_tests pipeline_tests audio_tests sinks_tests engine_tests
                                   speech_tests live_tests net_tests bench_tests tools_tests)
  cmake --build --preset "$preset" -j "$jobs" "${targets[@]}"
  echo "=== test: $preset"
  filter=()
  [ "$preset" = tsan ] && filter=(-L '^tsan$')
  log=build/ctest-$preset.log
  JALI_JACKD_LOG=$PWD/build/jackd-$preset.log start_jack_dummy
  set +e
  ctest --preset "$preset" -j "$jobs" "${filter[@]}" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  set -e
  stop_jack_dummy
  [ "$rc" -eq 0 ] || status=1
  # "100% tests passed, 0 tests failed out of 207"
  summary=$(grep -E 'tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -1)
  if [ -z "$summary" ]; then
    echo "test.sh: ctest ($preset) ran no test" >&2
    status=1
  else
    f=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<<"$summary")
    n=$(sed -E 's/.* failed out of ([0-9]+).*/\1/' <<<"$summary")
    passed=$((passed + n - f))
    failed=$((failed + f))
  fi
done
# Bounded fuzzing of the OSC decoder, the phoneme-event ingest, the map parser and the phoneme
# file readers (JSON lines, TextGrid).
fuzz_seconds=${JALI_FUZZ_SECONDS:-30}
if [ "$fuzz_seconds" != 0 ]; then
  echo "=== fuzz: ${fuzz_seconds}s per target"
  JALI_FUZZ_SECONDS=$fuzz_seconds tools/scripts/fuzz.sh || status=1
fi
echo "=== all presets ($presets)"
echo "tests: $passed passed, $failed failed"
exit $status
