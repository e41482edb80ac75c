#!/usr/bin/env python3
"""Build the JALI lip-sync evaluation corpus (Python 3 standard library only).

For every line of an utterance list (TSV: id, split, source, voice, options,
text) this writes, into the output folder of the line's split:

  NAME.wav         mono 16-bit PCM at the source's native sample rate
  NAME.txt         the transcript (one line)
  NAME.TextGrid    IntervalTiers "words" and "phones" (Montreal Forced Aligner
                   layout); phones in ARPAbet, vowels with stress digits;
                   silence = empty interval
  NAME.native.tsv  the same phone segmentation with the synthesizer's own
                   phone symbols and where each boundary came from

Sources:
  espeak    espeak-ng through the espeak_seg helper (exact sample boundaries)
  festival  Festival 2.5; the utterance's Segment relation (end times)
  flite     flite 2.2 through the flite_seg helper (Segment relation)
  human     a recording shipped in a Debian package; the TextGrid is an
            AUTOMATIC pocketsphinx alignment of the known transcript (see
            ps_align.py), not ground truth

usage: build_corpus.py --list utterances.tsv --bin BUILD_DIR
                       --out split=DIR [--out split=DIR ...] [--only ID,ID]
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import wave

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ps_align  # noqa: E402

ARPA_VOWELS = {'AA', 'AE', 'AH', 'AO', 'AW', 'AY', 'EH', 'ER', 'EY', 'IH',
               'IY', 'OW', 'OY', 'UH', 'UW'}

# --------------------------------------------------------------------------
# TextGrid


def fmt_time(t):
    s = '%.6f' % t
    s = s.rstrip('0').rstrip('.')
    return s if s else '0'


def fill_tier(intervals, xmax):
    """intervals: sorted (start, end, label); returns contiguous 0..xmax."""
    out = []
    t = 0.0
    for s, e, lab in intervals:
        if e - s <= 1e-9:
            continue
        if s > t + 1e-9:
            out.append((t, s, ''))
        elif s < t - 1e-9:
            raise ValueError('overlapping intervals at %.6f: %r' % (s, lab))
        out.append((max(s, t), e, lab))
        t = e
    if xmax > t + 1e-9:
        out.append((t, xmax, ''))
    # merge adjacent silences
    merged = []
    for iv in out:
        if merged and iv[2] == '' and merged[-1][2] == '':
            merged[-1] = (merged[-1][0], iv[1], '')
        else:
            merged.append(iv)
    return merged


def write_textgrid(path, xmax, tiers):
    lines = ['File type = "ooTextFile"', 'Object class = "TextGrid"', '',
             'xmin = 0', 'xmax = %s' % fmt_time(xmax), 'tiers? <exists>',
             'size = %d' % len(tiers), 'item []:']
    for ti, (name, ivs) in enumerate(tiers, 1):
        ivs = fill_tier(ivs, xmax)
        lines += ['    item [%d]:' % ti, '        class = "IntervalTier"',
                  '        name = "%s"' % name, '        xmin = 0',
                  '        xmax = %s' % fmt_time(xmax),
                  '        intervals: size = %d' % len(ivs)]
        for k, (s, e, lab) in enumerate(ivs, 1):
            lines += ['        intervals [%d]:' % k,
                      '            xmin = %s' % fmt_time(s),
                      '            xmax = %s' % fmt_time(e),
                      '            text = "%s"' % lab.replace('"', '""')]
    with open(path, 'w', encoding='utf-8') as f:
        f.write('\n'.join(lines) + '\n')


def wav_info(path):
    with wave.open(path, 'rb') as w:
        assert w.getnchannels() == 1 and w.getsampwidth() == 2, path
        return w.getframerate(), w.getnframes()


def norm_word(w):
    w = w.lower().strip()
    w = re.sub(r"^[^a-z0-9']+|[^a-z0-9']+$", '', w)
    return w


# --------------------------------------------------------------------------
# phone maps

# espeak-ng en-us phoneme mnemonics -> ARPAbet.  A tuple of two means the
# espeak phoneme covers two ARPAbet phones; the interval is split at the given
# fraction (not a synthesizer boundary: flagged "split" in NAME.native.tsv).
# 'R?' = an r that is dropped when the next phone is already an r.
ESPEAK_US = {
    'p': 'P', 'b': 'B', 't': 'T', 'd': 'D', 'k': 'K', 'g': 'G',
    't#': 'T', 't2': 'T', 'd#': 'D', 'd2': 'D', '?': 'T',
    'f': 'F', 'v': 'V', 'T': 'TH', 'D': 'DH', 's': 'S', 'z': 'Z',
    'S': 'SH', 'Z': 'ZH', 'h': 'HH', 'tS': 'CH', 'dZ': 'JH',
    'm': 'M', 'n': 'N', 'N': 'NG', 'l': 'L', 'r': 'R', 'r-': 'R',
    'w': 'W', 'j': 'Y',
    'a': 'AE', 'a#': 'AH', 'A:': 'AA', '0': 'AA', 'O:': 'AO', 'O2': 'AO',
    'O': 'AO', 'V': 'AH', '@': 'AH', '@2': 'AH', '@5': 'AH', '3': 'ER',
    '3:': 'ER', 'E': 'EH', 'eI': 'EY', 'I': 'IH', 'I2': 'IH', 'I#': 'IH',
    'i': 'IY', 'i:': 'IY', 'i@': 'IY', 'aI': 'AY', 'aU': 'AW', 'oU': 'OW',
    'OI': 'OY', 'U': 'UH', 'u:': 'UW',
    'aa': 'AE',  # en-us BATH vowel (afternoon, ask) = AE
    'A@': ('AA', 'R?', 0.6), 'O@': ('AO', 'R?', 0.6), 'o@': ('AO', 'R?', 0.6),
    'e@': ('EH', 'R?', 0.6), 'i@3': ('IH', 'R?', 0.6), 'U@': ('UH', 'R?', 0.6),
    'aI@': ('AY', 'ER', 0.5), 'aI3': ('AY', 'ER', 0.5), 'aU@': ('AW', 'ER', 0.5),
    '@L': ('AH', 'L', 0.35), 'n-': ('AH', 'N', 0.35), 'm-': ('AH', 'M', 0.35),
}
# espeak-ng "en" (British RP, non-rhotic): override the r-coloured vowels
ESPEAK_GB = dict(ESPEAK_US)
ESPEAK_GB.update({
    'A@': 'AA', 'O@': 'AO', 'o@': 'AO', 'e@': 'EH', 'i@3': 'IH', 'i@': 'IH',
    'U@': 'UH', '3': 'AH', 'oU': 'OW', 'aI@': ('AY', 'AH', 0.5),
    'aU@': ('AW', 'AH', 0.5), '0': 'AA', 'a': 'AE', 'aa': 'AA',
})
ESPEAK_PAUSE_TYPE = 0
ESPEAK_LIQUID, ESPEAK_NASAL, ESPEAK_VOWEL = 3, 8, 2

# Festival/flite US phone set ("radio") -> ARPAbet
RADIO = {
    'aa': 'AA', 'ae': 'AE', 'ah': 'AH', 'ao': 'AO', 'aw': 'AW', 'ax': 'AH',
    'axr': 'ER', 'ay': 'AY', 'b': 'B', 'ch': 'CH', 'd': 'D', 'dh': 'DH',
    'dx': 'D', 'eh': 'EH', 'er': 'ER', 'ey': 'EY', 'f': 'F', 'g': 'G',
    'hh': 'HH', 'hv': 'HH', 'ih': 'IH', 'iy': 'IY', 'jh': 'JH', 'k': 'K',
    'l': 'L', 'm': 'M', 'n': 'N', 'nx': 'N', 'ng': 'NG', 'ow': 'OW',
    'oy': 'OY', 'p': 'P', 'r': 'R', 's': 'S', 'sh': 'SH', 't': 'T',
    'th': 'TH', 'uh': 'UH', 'uw': 'UW', 'v': 'V', 'w': 'W', 'y': 'Y',
    'z': 'Z', 'zh': 'ZH',
    'el': ('AH', 'L', 0.35), 'en': ('AH', 'N', 0.35), 'em': ('AH', 'M', 0.35),
}
RADIO_REDUCED = {'ax', 'axr', 'el', 'en', 'em'}
RADIO_SIL = {'pau', 'h#', 'brth', 'sil'}


def with_stress(ph, stress):
    if ph in ARPA_VOWELS:
        return ph + str(stress)
    return ph


# --------------------------------------------------------------------------
# espeak-ng


def parse_kv(opts):
    d = {}
    for tok in opts.split():
        if '=' in tok:
            k, v = tok.split('=', 1)
            d[k] = v
    return d


def read_tsv(path):
    with open(path, encoding='utf-8') as f:
        rows = [l.rstrip('\n').split('\t') for l in f]
    return rows[0], rows[1:]


def espeak_stress_tokens(trace_path):
    """Phoneme tokens of the -x trace, in order, with stress digits."""
    toks = []
    with open(trace_path, encoding='utf-8') as f:
        for line in f:
            for word in line.split():
                for t in word.split('\u200c'):
                    if not t:
                        continue
                    stress = 0
                    while t and t[0] in "',%=":
                        if t[0] == "'":
                            stress = 1
                        elif t[0] == ',':
                            stress = 2
                        t = t[1:]
                    if t:
                        toks.append((t, stress))
    return toks


_COUNT_CACHE = {}


def espeak_phoneme_count(voice, word):
    key = (voice, word)
    if key not in _COUNT_CACHE:
        out = subprocess.run(['espeak-ng', '-v', voice, '-q', '-x', '--sep=\u200c', word],
                             capture_output=True, text=True, check=True).stdout
        n = 0
        for w in out.split():
            for t in w.split('\u200c'):
                t = t.lstrip("',%=")
                if t and not t.startswith('_') and t != ';':
                    n += 1
        _COUNT_CACHE[key] = max(1, n)
    return _COUNT_CACHE[key]


def synth_espeak(u, bindir, tmp, outbase):
    o = parse_kv(u['options'])
    prefix = os.path.join(tmp, u['id'])
    txt = prefix + '.in.txt'
    with open(txt, 'w', encoding='utf-8') as f:
        f.write(u['text'] + '\n')
    cmd = [os.path.join(bindir, 'espeak_seg'), u['voice'], o.get('rate', '175'),
           o.get('pitch', '50'), o.get('range', '50'), o.get('amp', '100'),
           o.get('gap', '0'), txt, prefix]
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
    shutil.copyfile(prefix + '.wav', outbase + '.wav')
    rate, nsamp = wav_info(outbase + '.wav')

    _, hooks = read_tsv(prefix + '.segs.tsv')
    end_sample = int(hooks[-1][1])
    assert hooks[-1][0] == 'END' and end_sample == nsamp
    # drop the duplicate alignment records espeak emits when its command
    # queue is full (same symbol, same sample, nothing generated between)
    segs = []
    for idx, s, ty, sym in hooks[:-1]:
        s, ty = int(s), int(ty)
        if segs and segs[-1]['sym'] == sym and segs[-1]['hook'] == s:
            continue
        segs.append({'sym': sym, 'type': ty, 'hook': s})
    _, pev = read_tsv(prefix + '.pev.tsv')
    if len(pev) != len(segs) or any(p[1] != s['sym'] for p, s in zip(pev, segs)):
        raise RuntimeError('%s: hook/event phoneme lists differ' % u['id'])
    for p, s in zip(pev, segs):
        s['event'] = int(p[0])
        assert s['event'] >= s['hook']

    # boundaries: start of the phoneme's own commands (includes the
    # pre-pause = stop closure); for a vowel after a nasal/liquid, espeak's
    # phoneme event (after the vowel-start frames that carry the consonant)
    for i, s in enumerate(segs):
        s['start'] = s['hook']
        s['src'] = 'hook'
        prev = segs[i - 1] if i > 0 else None
        if (s['type'] == ESPEAK_VOWEL and prev is not None
                and prev['type'] in (ESPEAK_LIQUID, ESPEAK_NASAL)
                and prev['sym'] != ';'):
            s['start'] = s['event']
            s['src'] = 'event'
    # linking ';' (espeak: "linking j ... don't show in ipa") is merged into
    # the following vowel
    keep = []
    for i, s in enumerate(segs):
        if s['sym'] == ';':
            if i + 1 < len(segs):
                segs[i + 1]['start'] = s['start']
                segs[i + 1]['src'] = 'hook(;)'
            continue
        keep.append(s)
    segs = keep
    for i, s in enumerate(segs):
        s['end'] = segs[i + 1]['start'] if i + 1 < len(segs) else end_sample

    # stress from the phoneme trace (same phoneme list, without pauses)
    toks = espeak_stress_tokens(prefix + '.trace.txt')
    speech = [s for s in segs if s['type'] != ESPEAK_PAUSE_TYPE]
    toks = [t for t in toks if t[0] != ';' and not t[0].startswith('_')]
    if [t[0] for t in toks] != [s['sym'] for s in speech]:
        raise RuntimeError('%s: trace/phoneme mismatch:\n%s\n%s' % (
            u['id'], [t[0] for t in toks], [s['sym'] for s in speech]))
    for s, t in zip(speech, toks):
        s['stress'] = t[1]

    # words from espeak word events (text offsets, 1-based characters)
    _, wev = read_tsv(prefix + '.words.tsv')
    # (length-0 word events mark clause-final pauses and END: not words)
    events = [(int(sample), int(pos)) for sample, pos, length, num in wev
              if num != '-1' and int(length) > 0]
    tokens = [(m.start(), m.group()) for m in re.finditer(r"[A-Za-z0-9']+", u['text'])]
    words = []
    for k, (sample, pos) in enumerate(events):
        nxt_sample = events[k + 1][0] if k + 1 < len(events) else end_sample + 1
        nxt_pos = events[k + 1][1] if k + 1 < len(events) else len(u['text']) + 1
        ph = [s for s in speech if sample <= s['hook'] < nxt_sample]
        toks = [t for p, t in tokens if pos - 1 <= p < nxt_pos - 1]
        if not ph or not toks:
            continue
        if len(toks) == 1:
            words.append({'text': norm_word(toks[0]), 'phones': ph})
            continue
        # espeak spoke several text words as one entry of its dictionary
        # (e.g. "of the", "to be") or one hyphenated word: split the
        # phonemes by the words' stand-alone phoneme counts
        counts = [espeak_phoneme_count(u['voice'], t) for t in toks]
        if sum(counts[:-1]) >= len(ph):
            tot = float(sum(counts))
            counts = [max(1, round(len(ph) * c / tot)) for c in counts]
        i = 0
        for j, t in enumerate(toks):
            n = len(ph) - i if j == len(toks) - 1 else min(counts[j], len(ph) - i - (len(toks) - 1 - j))
            if n > 0:
                words.append({'text': norm_word(t), 'phones': ph[i:i + n]})
            i += n

    table = ESPEAK_GB if u['voice'].split('+')[0] in ('en', 'en-gb') else ESPEAK_US
    phones, native = [], []
    for i, s in enumerate(segs):
        t0, t1 = s['start'] / rate, s['end'] / rate
        if s['end'] <= s['start']:
            if s['type'] != ESPEAK_PAUSE_TYPE:
                # espeak generated no samples of its own for this phoneme
                # (e.g. /l/ coarticulated into the preceding vowel)
                native.append((t0, t0, '', s['sym'], 'no_samples'))
            continue
        if s['type'] == ESPEAK_PAUSE_TYPE:
            native.append((t0, t1, '', s['sym'], s['src']))
            continue
        m = table.get(s['sym'])
        if m is None:
            raise RuntimeError('%s: no ARPAbet mapping for espeak phoneme %r'
                               % (u['id'], s['sym']))
        st = s.get('stress', 0)
        if isinstance(m, tuple):
            a, b, frac = m
            nxt = next((x for x in segs[i + 1:] if x['end'] > x['start']), None)
            if b == 'R?' and nxt is not None and nxt['sym'] in ('r', 'r-'):
                phones.append((t0, t1, with_stress(a, st)))
                native.append((t0, t1, with_stress(a, st), s['sym'], s['src']))
                continue
            b = 'R' if b == 'R?' else b
            tm = t0 + (t1 - t0) * frac
            sa = 0 if s['sym'] in ('@L', 'n-', 'm-') else st
            phones.append((t0, tm, with_stress(a, sa)))
            phones.append((tm, t1, with_stress(b, 0)))
            native.append((t0, tm, with_stress(a, sa), s['sym'], s['src']))
            native.append((tm, t1, with_stress(b, 0), s['sym'], 'split'))
        else:
            phones.append((t0, t1, with_stress(m, st)))
            native.append((t0, t1, with_stress(m, st), s['sym'], s['src']))
    wivs = []
    for w in words:
        ps = [p for p in w['phones'] if p['end'] > p['start']]
        if ps:
            wivs.append((ps[0]['start'] / rate, ps[-1]['end'] / rate, w['text']))
    return nsamp / rate, wivs, phones, native


# --------------------------------------------------------------------------
# Festival

FESTIVAL_SCM = r'''
(%(voice)s)
(set! utt1 (Utterance Text "%(text)s"))
(utt.synth utt1)
(utt.save.wave utt1 "%(wav)s" 'riff)
(set! fd (fopen "%(segs)s" "w"))
(format fd "name\tend_s\tstress\tword_id\tword\n")
(mapcar
 (lambda (s)
   (format fd "%%s\t%%s\t%%s\t%%s\t%%s\n"
           (item.name s) (item.feat s "end")
           (item.feat s "R:SylStructure.parent.stress")
           (item.feat s "R:SylStructure.parent.parent.id")
           (item.feat s "R:SylStructure.parent.parent.name")))
 (utt.relation.items utt1 'Segment))
(fclose fd)
'''


def scheme_str(s):
    return s.replace('\\', '\\\\').replace('"', '\\"')


def segs_to_tiers(u, rows, dur, word_key):
    """rows: dicts name,end,stress,word_key,word (Festival/flite)."""
    phones, native, words = [], [], []
    t = 0.0
    cur = None
    for r in rows:
        end = min(float(r['end']), dur)
        name = r['name']
        if end <= t:
            continue
        if name in RADIO_SIL:
            native.append((t, end, '', name, 'segment'))
            cur = None
            t = end
            continue
        m = RADIO.get(name)
        if m is None:
            raise RuntimeError('%s: no ARPAbet mapping for %r' % (u['id'], name))
        try:
            st = int(r['stress'])
        except ValueError:
            st = 0
        st = 1 if st > 0 else 0
        if name in RADIO_REDUCED:
            st = 0
        if isinstance(m, tuple):
            a, b, frac = m
            tm = t + (end - t) * frac
            phones += [(t, tm, with_stress(a, 0)), (tm, end, b)]
            native += [(t, tm, with_stress(a, 0), name, 'segment'),
                       (tm, end, b, name, 'split')]
        else:
            phones.append((t, end, with_stress(m, st)))
            native.append((t, end, with_stress(m, st), name, 'segment'))
        wk = r[word_key]
        if cur is not None and cur[0] == wk:
            words[-1][1] = end
        else:
            words.append([t, end, norm_word(r['word'])])
            cur = (wk,)
        t = end
    return [tuple(w) for w in words], phones, native


def synth_festival(u, bindir, tmp, outbase):
    prefix = os.path.join(tmp, u['id'])
    scm = prefix + '.scm'
    with open(scm, 'w', encoding='utf-8') as f:
        f.write(FESTIVAL_SCM % {'voice': u['voice'], 'text': scheme_str(u['text']),
                                'wav': prefix + '.wav', 'segs': prefix + '.segs.tsv'})
    subprocess.run(['festival', '-b', scm], check=True)
    # Festival writes the file header with its own layout; normalise to a
    # plain 44-byte RIFF header with sox (no resampling, no dither)
    subprocess.run(['sox', '-R', '-D', prefix + '.wav', '-b', '16', '-e', 'signed-integer',
                    '-c', '1', outbase + '.wav'], check=True)
    rate, nsamp = wav_info(outbase + '.wav')
    dur = nsamp / rate
    _, rows = read_tsv(prefix + '.segs.tsv')
    rows = [dict(zip(['name', 'end', 'stress', 'wid', 'word'], r)) for r in rows]
    words, phones, native = segs_to_tiers(u, rows, dur, 'wid')
    return dur, words, phones, native


def synth_flite(u, bindir, tmp, outbase):
    prefix = os.path.join(tmp, u['id'])
    txt = prefix + '.in.txt'
    with open(txt, 'w', encoding='utf-8') as f:
        f.write(u['text'] + '\n')
    subprocess.run([os.path.join(bindir, 'flite_seg'), u['voice'], txt, prefix],
                   check=True, stderr=subprocess.DEVNULL)
    shutil.copyfile(prefix + '.wav', outbase + '.wav')
    rate, nsamp = wav_info(outbase + '.wav')
    dur = nsamp / rate
    _, rows = read_tsv(prefix + '.segs.tsv')
    rows = [dict(zip(['name', 'end', 'stress', 'wid', 'word'], r)) for r in rows]
    words, phones, native = segs_to_tiers(u, rows, dur, 'wid')
    return dur, words, phones, native


# --------------------------------------------------------------------------
# human recordings shipped in Debian packages


def copy_human(u, bindir, tmp, outbase):
    o = parse_kv(u['options'])
    src = u['voice']
    if src.endswith('.raw'):
        subprocess.run(['sox', '-R', '-D', '-t', 'raw', '-r', o.get('rate', '16000'), '-e',
                        'signed-integer', '-b', '16', '-c', '1', '-L', src,
                        outbase + '.wav'], check=True)
    else:
        subprocess.run(['sox', '-R', '-D', src, '-b', '16', '-e', 'signed-integer', '-c', '1',
                        outbase + '.wav'], check=True)
    rate, nsamp = wav_info(outbase + '.wav')
    dur = nsamp / rate
    words, phones = ps_align.align_transcript(outbase + '.wav', u['text'], tmp)
    native = [(s, e, p, 'pocketsphinx', 'auto') for s, e, p in phones]
    return dur, words, phones, native


SOURCES = {'espeak': synth_espeak, 'festival': synth_festival,
           'flite': synth_flite, 'human': copy_human}


def load_list(path):
    utts = []
    with open(path, encoding='utf-8') as f:
        for line in f:
            if not line.strip() or line.startswith('#'):
                continue
            parts = line.rstrip('\n').split('\t')
            if len(parts) != 6:
                raise ValueError('bad line (need 6 tab-separated fields): %r' % line)
            utts.append(dict(zip(['id', 'split', 'source', 'voice', 'options', 'text'],
                                 parts)))
    return utts


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--list', required=True)
    ap.add_argument('--bin', required=True)
    ap.add_argument('--out', action='append', required=True,
                    help='split=DIR, e.g. eval=OUT')
    ap.add_argument('--only', default='')
    args = ap.parse_args()
    outs = dict(o.split('=', 1) for o in args.out)
    only = set(filter(None, args.only.split(',')))
    tmp = tempfile.mkdtemp(prefix='jali_corpus_')
    try:
        for u in load_list(args.list):
            if u['split'] not in outs or (only and u['id'] not in only):
                continue
            od = outs[u['split']]
            os.makedirs(od, exist_ok=True)
            base = os.path.join(od, u['id'])
            dur, words, phones, native = SOURCES[u['source']](u, args.bin, tmp, base)
            with open(base + '.txt', 'w', encoding='utf-8') as f:
                f.write(u['text'] + '\n')
            write_textgrid(base + '.TextGrid', dur, [('words', words), ('phones', phones)])
            with open(base + '.native.tsv', 'w', encoding='utf-8') as f:
                f.write('start_s\tend_s\tphone\tnative\tboundary_source\n')
                for s, e, p, n, src in native:
                    f.write('%s\t%s\t%s\t%s\t%s\n' % (fmt_time(s), fmt_time(e), p, n, src))
            print('%-34s %-8s %6.2f s  %3d words %4d phones' % (
                u['id'], u['source'], dur, len(words), len(phones)))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == '__main__':
    main()
