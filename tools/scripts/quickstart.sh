#!/usr/bin/env bash
# The README's main command: installs the build's packages, builds, then streams a bundled
# sample (the espeak-ng "Bob bought my mom a pumpkin pie." utterance and its TextGrid) through
# the real-time engine at real speed, with a live terminal meter of JA/LI, the jaw and the
# strongest visemes, and finally prints what the offline render of the same speech makes and
# its constraint audit (does every bilabial close the lips, ...).
#
# The look-ahead is 250 ms: the TextGrid's phonemes are released as a streaming aligner would
# have them (at each phoneme's end), and a shorter look-ahead shows less of each articulation
# (`jali bench --sweep-latency` gives the trade-off; docs/runtime.md).
set -euo pipefail
cd "$(dirname "$0")/../.."
tools/scripts/install-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)" --target jali
sample=tests/data/corpus/espeak_bilabial
jali=build/default/tools/jali
echo "== streaming $sample.wav in real time (look-ahead 250 ms) =="
"$jali" stream "$sample.wav" --phonemes "$sample.TextGrid" --realtime --latency 250 --meter
echo "== offline render of the same speech =="
exec "$jali" render "$sample.wav" --phonemes "$sample.TextGrid" --summary --audit
