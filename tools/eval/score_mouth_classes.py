#!/usr/bin/env python3
"""Score JALI per-frame output against a ground-truth TextGrid at phone midpoints.

Python 3 standard library only.

  score_mouth_classes.py FRAMES.csv GT.TextGrid [FRAMES.csv GT.TextGrid ...]   per file + pooled
  score_mouth_classes.py --dir CSVDIR --gt GTDIR [--suffix .csv]               every GTDIR/NAME.TextGrid with CSVDIR/NAME<suffix>
  score_mouth_classes.py --compare A.csv B.csv [--tg GT.TextGrid]              agreement of two frame CSVs
options: --threshold W (default 0.10)  --range T0:T1 (only phones whose midpoint lies in [T0,T1) s)
         --json OUT.json (per-file and pooled numbers)  --quiet (pooled line only)  --groups (pool per source)

FRAMES.csv: as written by `jali render --format csv` or `jali stream --csv`:
  t,ja,li,jaw,<21 viseme weights: Ah,Aa,Eh,Ee,Ih,Schwa,Oh,U,Oo,Uh,Eu,R,W,JY,ShChZh,SZ,Th,FV,MBP,LNTD,GK>
GT.TextGrid: MFA layout, tier "phones" in ARPAbet (stress digits), silence = empty/sil/sp/spn.

Method
 * For every ground-truth interval of the phones tier take its midpoint and the frame whose t is
   nearest to it.  Predicted viseme = the column with the largest weight; if that weight is below
   --threshold (0.10: every weight under 10 % of full activation = a face at rest) the prediction
   is "rest".
 * Ground-truth classes use the repo's own tables:
     ARPAbet -> Apple phoneme  coarticulation/data/arpabet.tsv (AH0 -> AX, AH1/AH2 -> UX, HH -> h ...)
     phoneme -> viseme         coarticulation/data/visemes.tsv
     phoneme -> Rhubarb A-H,X  runtime/speech/pocketsphinx_scoring.cpp (rhubarb_shape; kShapeRows)
   h has no shape of its own ("neighbours"): it takes the label of the next phone of its run of
   speech with a shape of its own, else the previous one -- the rule of frame_labels() in
   pocketsphinx_scoring.cpp.  Pauses are viseme "rest" and Rhubarb X.
 * Viseme -> Rhubarb class (for the prediction), derived from visemes.tsv: the Rhubarb shapes of
   the phonemes the viseme serves, majority vote, ties to the phoneme listed first:
     Ah->D (AA AY AW: D; AO: E; AX: C)   Aa->C  Eh->C  Ee->B  Ih->B  Schwa->B  Oh->F (OW F, OY E)
     U->F  Oo->E  Uh->C  Eu->E  R->E  W->F  JY->B  ShChZh->B  SZ->B  Th->B  FV->G  MBP->A
     LNTD->B (n t d: B; l: H)  GK->B  rest->X
   Because LNTD also serves l, Rhubarb H can never be predicted exactly; "rh_any" counts a
   prediction correct when ANY phoneme of the predicted viseme has the ground-truth class (an
   upper-bound-ish lenient score; it only differs for Ah, Oh and LNTD).
Metrics (per file and pooled over all phones = micro average):
  rh      Rhubarb-class accuracy over speech phones (pauses excluded)
  rh+X    the same with every pause interval scored too (expected class X)
  bilab   Rhubarb accuracy over ground-truth P B M (expected A)
  vis     21-viseme accuracy over speech phones (h -> its neighbour's viseme)
  vis+r   21-viseme accuracy incl. pauses (expected rest)
  rh_any  lenient Rhubarb accuracy (see above), speech phones
"""
import argparse
import bisect
import csv
import json
import os
import re
import sys

VISEMES = ['Ah', 'Aa', 'Eh', 'Ee', 'Ih', 'Schwa', 'Oh', 'U', 'Oo', 'Uh', 'Eu', 'R', 'W', 'JY',
           'ShChZh', 'SZ', 'Th', 'FV', 'MBP', 'LNTD', 'GK']
REST = 'rest'

# coarticulation/data/arpabet.tsv (read direction): ARPAbet (no digit) -> Apple phoneme
ARPA2APPLE = {
    'AA': 'AA', 'AE': 'AE', 'AO': 'AO', 'AW': 'AW', 'AY': 'AY', 'EH': 'EH', 'ER': 'ER',
    'EY': 'EY', 'IH': 'IH', 'IY': 'IY', 'OW': 'OW', 'OY': 'OY', 'UH': 'UH', 'UW': 'UW',
    'B': 'b', 'CH': 'C', 'D': 'd', 'DH': 'D', 'F': 'f', 'G': 'g', 'HH': 'h', 'JH': 'J',
    'K': 'k', 'L': 'l', 'M': 'm', 'N': 'n', 'NG': 'N', 'P': 'p', 'R': 'r', 'S': 's',
    'SH': 'S', 'T': 't', 'TH': 'T', 'V': 'v', 'W': 'w', 'Y': 'y', 'Z': 'z', 'ZH': 'Z',
}
PAUSE_LABELS = {'', 'SIL', 'SP', 'SPN'}

# coarticulation/data/visemes.tsv: Apple phoneme -> viseme (None = neighbours)
APPLE2VIS = {
    'AA': 'Ah', 'AO': 'Ah', 'AX': 'Ah', 'AY': 'Ah', 'AW': 'Ah', 'AE': 'Aa', 'EH': 'Eh',
    'EY': 'Eh', 'IY': 'Ee', 'IH': 'Ih', 'IX': 'Schwa', 'OW': 'Oh', 'OY': 'Oh', 'UW': 'U',
    'UH': 'Oo', 'UX': 'Uh', 'ER': 'Eu', 'r': 'R', 'w': 'W', 'y': 'JY', 'S': 'ShChZh',
    'C': 'ShChZh', 'Z': 'ShChZh', 'J': 'ShChZh', 's': 'SZ', 'z': 'SZ', 'T': 'Th', 'D': 'Th',
    'f': 'FV', 'v': 'FV', 'm': 'MBP', 'b': 'MBP', 'p': 'MBP', 'l': 'LNTD', 'n': 'LNTD',
    't': 'LNTD', 'd': 'LNTD', 'g': 'GK', 'k': 'GK', 'N': 'GK', 'h': None,
}

# runtime/speech/pocketsphinx_scoring.cpp kShapeRows: Apple phoneme -> Rhubarb (None = neighbours)
APPLE2RH = {
    'AA': 'D', 'AW': 'D', 'AY': 'D', 'AE': 'C', 'EH': 'C', 'EY': 'C', 'UX': 'C', 'AX': 'C',
    'IY': 'B', 'IH': 'B', 'IX': 'B', 'AO': 'E', 'ER': 'E', 'OY': 'E', 'UH': 'E', 'UW': 'F',
    'OW': 'F', 'w': 'F', 'm': 'A', 'b': 'A', 'p': 'A', 'f': 'G', 'v': 'G', 'l': 'H', 'r': 'E',
    's': 'B', 'z': 'B', 'S': 'B', 'Z': 'B', 'C': 'B', 'J': 'B', 't': 'B', 'd': 'B', 'T': 'B',
    'D': 'B', 'n': 'B', 'N': 'B', 'k': 'B', 'g': 'B', 'y': 'B', 'h': None,
}


def derive_vis2rh():
    """viseme -> (majority Rhubarb class, set of classes of all its phonemes)."""
    order = list(APPLE2VIS)  # visemes.tsv row order
    out = {}
    for v in VISEMES:
        shapes = [APPLE2RH[p] for p in order if APPLE2VIS[p] == v]
        best = max(shapes, key=lambda s: (shapes.count(s), -shapes.index(s)))
        out[v] = (best, set(shapes))
    out[REST] = ('X', {'X'})
    return out


VIS2RH = derive_vis2rh()


def apple_of(label):
    """ARPAbet label -> Apple phoneme, or None for a pause."""
    lab = label.strip().upper()
    if lab in PAUSE_LABELS:
        return None
    m = re.match(r'^([A-Z]+)(\d?)$', lab)
    if not m or m.group(1) not in ARPA2APPLE and m.group(1) != 'AH':
        raise ValueError('unknown phone label %r' % label)
    base, digit = m.group(1), m.group(2)
    if base == 'AH':
        return 'UX' if digit in ('1', '2') else 'AX'
    return ARPA2APPLE[base]


def read_phones(path):
    """phones tier of a (long-format) TextGrid: list of (xmin, xmax, text)."""
    txt = open(path, encoding='utf-8').read()
    tiers = re.split(r'\n\s*item \[\d+\]:\s*\n', txt)[1:]
    for t in tiers:
        name = re.search(r'name = "(.*)"', t).group(1)
        if name != 'phones':
            continue
        return [(float(a), float(b), c.replace('""', '"')) for a, b, c in
                re.findall(r'xmin = ([\d.eE+-]+)\s*\n\s*xmax = ([\d.eE+-]+)\s*\n\s*text = "((?:[^"]|"")*)"', t)]
    raise ValueError('%s: no phones tier' % path)


def resolve_neighbours(apples, table):
    """labels per interval; None for pauses -> table value, h -> neighbours rule."""
    lab = [table[a] if a is not None else 'PAUSE' for a in apples]
    out = list(lab)
    for i, l in enumerate(lab):
        if l is not None:
            continue
        found = None
        j = i + 1
        while j < len(lab) and lab[j] != 'PAUSE':
            if lab[j] is not None:
                found = lab[j]
                break
            j += 1
        if found is None:
            j = i - 1
            while j >= 0 and lab[j] != 'PAUSE':
                if lab[j] is not None:
                    found = lab[j]
                    break
                j -= 1
        out[i] = found if found is not None else 'PAUSE'
    return out


def ground_truth(tg):
    ivs = read_phones(tg)
    apples = [apple_of(t) for _, _, t in ivs]
    vis = resolve_neighbours(apples, APPLE2VIS)
    rh = resolve_neighbours(apples, APPLE2RH)
    rows = []
    for (a, b, t), ap, v, r in zip(ivs, apples, vis, rh):
        pause = ap is None
        rows.append({'mid': 0.5 * (a + b), 'label': t, 'pause': pause,
                     'vis': REST if (pause or v == 'PAUSE') else v,
                     'rh': 'X' if (pause or r == 'PAUSE') else r,
                     'bilabial': ap in ('m', 'b', 'p')})
    return rows


def read_frames(path):
    with open(path, newline='') as f:
        rd = csv.reader(f)
        head = next(rd)
        if head[0] != 't':
            raise ValueError('%s: first column must be t' % path)
        idx = [head.index(v) for v in VISEMES]
        ts, ws = [], []
        for row in rd:
            if not row:
                continue
            ts.append(float(row[0]))
            ws.append([float(row[i]) for i in idx])
    return ts, ws


def predict(ws_row, threshold):
    k = max(range(len(VISEMES)), key=lambda i: ws_row[i])
    return VISEMES[k] if ws_row[k] >= threshold else REST


def nearest(ts, t):
    i = bisect.bisect_left(ts, t)
    if i <= 0:
        return 0
    if i >= len(ts):
        return len(ts) - 1
    return i if ts[i] - t < t - ts[i - 1] else i - 1


KEYS = ['rh', 'rhX', 'bilab', 'vis', 'visR', 'rh_any']


def empty():
    return {k: [0, 0] for k in KEYS}


def score_file(csv_path, tg_path, threshold, rng=None):
    ts, ws = read_frames(csv_path)
    c = empty()
    for g in ground_truth(tg_path):
        if rng and not (rng[0] <= g['mid'] < rng[1]):
            continue
        pv = predict(ws[nearest(ts, g['mid'])], threshold)
        prh, prh_set = VIS2RH[pv]
        ok_rh = prh == g['rh']
        ok_vis = pv == g['vis']
        c['rhX'][0] += ok_rh; c['rhX'][1] += 1
        c['visR'][0] += ok_vis; c['visR'][1] += 1
        if g['pause']:
            continue
        c['rh'][0] += ok_rh; c['rh'][1] += 1
        c['vis'][0] += ok_vis; c['vis'][1] += 1
        c['rh_any'][0] += g['rh'] in prh_set; c['rh_any'][1] += 1
        if g['bilabial']:
            c['bilab'][0] += ok_rh; c['bilab'][1] += 1
    return c


def add(a, b):
    for k in KEYS:
        a[k][0] += b[k][0]; a[k][1] += b[k][1]


def pct(x):
    return 100.0 * x[0] / x[1] if x[1] else float('nan')


def fmt_row(name, c):
    return '%-34s %4d %6.1f %6.1f %6.1f(%3d) %6.1f %6.1f %6.1f' % (
        name[:34], c['rh'][1], pct(c['rh']), pct(c['rhX']), pct(c['bilab']), c['bilab'][1],
        pct(c['vis']), pct(c['visR']), pct(c['rh_any']))


HEADER = '%-34s %4s %6s %6s %11s %6s %6s %6s' % ('file', 'n', 'rh', 'rh+X', 'bilab(n)', 'vis',
                                                 'vis+r', 'rh_any')


def group_of(name):
    parts = os.path.basename(name).split('_')  # source_voice_... (e.g. flite_awb, human_cards)
    return '_'.join(parts[:2])


def compare(a, b, threshold, tg=None):
    ta, wa = read_frames(a)
    tb, wb = read_frames(b)
    n = min(len(ta), len(tb))
    same_v = sum(predict(wa[i], threshold) == predict(wb[i], threshold) for i in range(n))
    same_r = sum(VIS2RH[predict(wa[i], threshold)][0] == VIS2RH[predict(wb[i], threshold)][0]
                 for i in range(n))
    mad = sum(abs(x - y) for i in range(n) for x, y in zip(wa[i], wb[i])) / max(1, n * len(VISEMES))
    print('frames: %d vs %d (compared %d)' % (len(ta), len(tb), n))
    print('per-frame agreement: viseme %.1f %%, Rhubarb class %.1f %%; mean |weight diff| %.4f'
          % (100.0 * same_v / max(1, n), 100.0 * same_r / max(1, n), mad))
    if tg:
        pts = [g['mid'] for g in ground_truth(tg) if not g['pause']]
        sv = sum(predict(wa[nearest(ta, t)], threshold) == predict(wb[nearest(tb, t)], threshold)
                 for t in pts)
        sr = sum(VIS2RH[predict(wa[nearest(ta, t)], threshold)][0] ==
                 VIS2RH[predict(wb[nearest(tb, t)], threshold)][0] for t in pts)
        print('at %d phone midpoints: viseme %.1f %%, Rhubarb %.1f %%' % (
            len(pts), 100.0 * sv / max(1, len(pts)), 100.0 * sr / max(1, len(pts))))
        print(HEADER)
        for p in (a, b):
            print(fmt_row(os.path.basename(p), score_file(p, tg, threshold)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('pairs', nargs='*', help='FRAMES.csv GT.TextGrid ...')
    ap.add_argument('--dir'); ap.add_argument('--gt'); ap.add_argument('--suffix', default='.csv')
    ap.add_argument('--compare', nargs=2, metavar=('A', 'B'))
    ap.add_argument('--tg', help='with --compare: ground truth for midpoint comparison')
    ap.add_argument('--threshold', type=float, default=0.10)
    ap.add_argument('--range', help='T0:T1 seconds')
    ap.add_argument('--json'); ap.add_argument('--quiet', action='store_true')
    ap.add_argument('--groups', action='store_true')
    ap.add_argument('--label', default='POOLED')
    args = ap.parse_args()
    if args.compare:
        compare(args.compare[0], args.compare[1], args.threshold, args.tg)
        return
    pairs = list(zip(args.pairs[0::2], args.pairs[1::2]))
    if args.dir:
        for f in sorted(os.listdir(args.gt)):
            if f.endswith('.TextGrid'):
                c = os.path.join(args.dir, f[:-9] + args.suffix)
                if os.path.exists(c):
                    pairs.append((c, os.path.join(args.gt, f)))
                else:
                    print('missing: %s' % c, file=sys.stderr)
    if not pairs:
        ap.error('nothing to score')
    rng = tuple(map(float, args.range.split(':'))) if args.range else None
    pooled, groups, per = empty(), {}, {}
    if not args.quiet:
        print(HEADER)
    for c, g in pairs:
        s = score_file(c, g, args.threshold, rng)
        name = os.path.basename(g)[:-9]
        per[name] = s
        add(pooled, s)
        add(groups.setdefault(group_of(name), empty()), s)
        if not args.quiet:
            print(fmt_row(name, s))
    if args.groups:
        for k in sorted(groups):
            print(fmt_row('[%s]' % k, groups[k]))
    print(fmt_row(args.label + ' (%d files)' % len(pairs), pooled))
    if args.json:
        with open(args.json, 'w') as f:
            json.dump({'threshold': args.threshold, 'pooled': pooled, 'groups': groups,
                       'files': per}, f, indent=1)


if __name__ == '__main__':
    main()
