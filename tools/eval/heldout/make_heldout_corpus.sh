#!/bin/bash
# make_heldout_corpus.sh - synthesize (or copy and align) every utterance of a
# held-out list into OUTDIR: NAME.wav/.txt/.TextGrid/.native.tsv, then
# boundary_check.tsv (verify_boundaries.py) and pocketsphinx_alignment_error.txt
# (ps_eval.py). See README.md beside this script.
# usage: tools/eval/heldout/make_heldout_corpus.sh LIST OUTDIR
set -euo pipefail
if [ $# -ne 2 ]; then
    echo "usage: $0 LIST OUTDIR   (LIST: set_a.tsv or set_b.tsv beside this script)" >&2
    exit 2
fi
export PYTHONDONTWRITEBYTECODE=1
HERE="$(cd "$(dirname "$0")" && pwd)"
LIST="$1"
OUT="$(realpath -m "$2")"
BUILD="$(mktemp -d)"; trap 'rm -rf "$BUILD"' EXIT
# the helpers that read the synthesizers' own phone timing
cc -O2 -Wall -o "$BUILD/espeak_seg" "$HERE/espeak_seg.c" -lespeak-ng
cc -O2 -Wall -o "$BUILD/flite_seg" "$HERE/flite_seg.c" \
   -lflite_cmu_us_kal -lflite_cmu_us_kal16 -lflite_cmu_us_awb -lflite_cmu_us_rms \
   -lflite_cmu_us_slt -lflite_usenglish -lflite_cmulex -lflite -lm
mkdir -p "$OUT"
# the lines of split "eval" (all lines of set_a.tsv and set_b.tsv) go to OUT
python3 "$HERE/build_corpus.py" --list "$LIST" --bin "$BUILD" --out "eval=$OUT"
# checks: they report, they do not stop the run
python3 "$HERE/verify_boundaries.py" "$OUT" || true
python3 "$HERE/ps_eval.py" "$OUT" > "$OUT/pocketsphinx_alignment_error.txt" || true
tail -7 "$OUT/pocketsphinx_alignment_error.txt"
