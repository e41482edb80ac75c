#!/usr/bin/env python3
"""Long test files made from held-out set A (the output folder of
make_heldout_corpus.sh set_a.tsv):

  joined.wav/.TextGrid/.parts.tsv      set A's utterances in shuffled order until
                                       about 4 minutes, resampled to 16 kHz, with
                                       0.5-1.5 s of digital silence between them
  quiet_loud.wav/.TextGrid/.parts.tsv  human_librivox_0930 and festival_slt_bilabial
                                       peak-normalised to -21 dBFS (quiet), then the
                                       same two at -1 dBFS (full)

The TextGrids are the utterances' tiers shifted by their offsets; pauses are empty
intervals. .parts.tsv says which utterance is where. Deterministic: a fixed seed
for the order and pauses, sox without dither (-D) and with a fixed seed (-R).

usage: make_joined.py SET_A_DIR OUTDIR
"""
import os, random, shutil, subprocess, sys, tempfile, wave
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import build_corpus as bc          # noqa: E402  (write_textgrid)
import verify_boundaries as vb     # noqa: E402  (read_tiers)
SR = 16000

def sox(*a):
    subprocess.run(['sox', '-R', '-D'] + list(a), check=True)

def nframes(p):
    with wave.open(p) as w:
        assert w.getframerate() == SR
        return w.getnframes()

def build(src, out, parts, tmp):
    """parts: list of (name, sox effects) or ('GAP', seconds)."""
    wavs, words, phones, t, segs = [], [], [], 0, []
    for k, p in enumerate(parts):
        f = os.path.join(tmp, '%s_%03d.wav' % (os.path.basename(out), k))
        if p[0] == 'GAP':
            with wave.open(f, 'wb') as w:
                w.setnchannels(1); w.setsampwidth(2); w.setframerate(SR)
                w.writeframes(b'\0\0' * int(round(p[1] * SR)))
        else:
            name, eff = p
            sox('-G', os.path.join(src, name + '.wav'), '-r', str(SR), '-c', '1', '-b', '16', '-e', 'signed-integer', f, *eff)
            n = nframes(f)
            tiers = vb.read_tiers(os.path.join(src, name + '.TextGrid'))
            off, end = t / SR, (t + n) / SR
            for tier, acc in (('words', words), ('phones', phones)):
                for s, e, lab in tiers[tier]:
                    if lab:
                        acc.append((off + s, min(off + e, end), lab))
            segs.append((name, off, end))
        t += nframes(f)
        wavs.append(f)
    sox(*wavs, out + '.wav')
    dur = nframes(out + '.wav') / SR
    bc.write_textgrid(out + '.TextGrid', dur, [('words', words), ('phones', phones)])
    return segs, dur

def main():
    if len(sys.argv) != 3:
        sys.exit('usage: make_joined.py SET_A_DIR OUTDIR')
    src, outdir = sys.argv[1], sys.argv[2]
    os.makedirs(outdir, exist_ok=True)
    tmp = tempfile.mkdtemp()
    try:
        joined(src, outdir, tmp)
        quiet_loud(src, outdir, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

def joined(src, outdir, tmp):
    names = sorted(f[:-4] for f in os.listdir(src) if f.endswith('.wav'))
    rnd = random.Random(20240611)
    order = list(names); rnd.shuffle(order)
    parts = [('GAP', 0.5)]
    total = 0.5
    for n in order:  # shuffled utterances until about 4 minutes
        with wave.open(os.path.join(src, n + '.wav')) as w:
            d = w.getnframes() / w.getframerate()
        g = round(rnd.uniform(0.5, 1.5), 3)
        parts += [(n, []), ('GAP', g)]
        total += d + g
        if total >= 238.0:
            break
    segs, dur = build(src, os.path.join(outdir, 'joined'), parts, tmp)
    with open(os.path.join(outdir, 'joined.parts.tsv'), 'w') as f:
        f.write('name\tstart_s\tend_s\n')
        for s in segs: f.write('%s\t%.6f\t%.6f\n' % s)
    print('joined: %d utterances, %.1f s' % (len(segs), dur))

def quiet_loud(src, outdir, tmp):
    # each utterance peak-normalised to -1 dBFS ("full"); quiet = full - 20 dB
    ql = ['human_librivox_0930', 'festival_slt_bilabial']
    full, quiet = ['gain', '-n', '-1'], ['gain', '-n', '-21']
    parts = [('GAP', 0.5), (ql[0], quiet), ('GAP', 1.0), (ql[1], quiet), ('GAP', 1.0),
             (ql[0], full), ('GAP', 1.0), (ql[1], full), ('GAP', 0.5)]
    segs, dur = build(src, os.path.join(outdir, 'quiet_loud'), parts, tmp)
    with open(os.path.join(outdir, 'quiet_loud.parts.tsv'), 'w') as f:
        f.write('name\tlevel\tstart_s\tend_s\n')
        for (n, a, b), lev in zip(segs, ['quiet(-21dBFS peak)', 'quiet(-21dBFS peak)', 'full(-1dBFS peak)', 'full(-1dBFS peak)']):
            f.write('%s\t%s\t%.6f\t%.6f\n' % (n, lev, a, b))
    q_end = segs[1][2] + 0.5
    print('quiet_loud: %.2f s; quiet 0 .. %.3f s, loud %.3f .. %.3f s' % (dur, q_end, q_end, dur))

if __name__ == '__main__':
    main()
