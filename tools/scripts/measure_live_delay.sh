#!/usr/bin/env bash
# Measures how far the mouth trails the voice at a VMC receiver with `jali live` (phonemes from
# its recognizer) through JACK: speech files are played into the capture ports of a running
# `jali live --profile vmc --latency L`, every arriving datagram is dated, and the delay of each
# speech onset and bilabial closure is reported (median and p90; definition and current figures:
# docs/runtime.md, "End-to-end delay of `jali live`"). Starts a JACK dummy server if none runs.
#   tools/scripts/measure_live_delay.sh                       the corpus (tests/data/corpus), L = 60 and 90 ms
#   tools/scripts/measure_live_delay.sh DIR|FILE.wav ...      other speech (each wav with a TextGrid beside it)
#   JALI_LIVE_DELAY_LATENCIES="60" tools/scripts/measure_live_delay.sh ...   other look-aheads (ms)
#   JALI_LIVE_DELAY_TSV=events.tsv tools/scripts/measure_live_delay.sh ...   every event's figures to a file
# Needs the jali and tools_tests targets built (cmake --build --preset default --target tools_tests).
set -euo pipefail
cd "$(dirname "$0")/../.."

suite=${JALI_BUILD_DIR:-build/default}/tests/tools_tests
if [ ! -x "$suite" ]; then
  echo "measure_live_delay: $suite not found; build it: cmake --build --preset default --target tools_tests" >&2
  exit 2
fi

source tools/scripts/jack-dummy.sh
start_jack_dummy

export JALI_LIVE_DELAY_FILES="$*"
set +e
"$suite" "[.live_delay]"
status=$?
stop_jack_dummy
exit $status
