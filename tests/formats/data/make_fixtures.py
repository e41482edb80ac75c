#!/usr/bin/env python3
"""Makes the phoneme-file test fixtures from the dev corpus (Python 3 standard library only).

  python3 tests/formats/data/make_fixtures.py      # from the repository root

Writes
  tests/formats/data/   valid variants of corpus/espeak_bilabial.TextGrid: Praat short text
                        format, UTF-8 with BOM, UTF-16 LE and BE (with BOM; BE with CRLF line
                        ends), an IPA-labelled copy (UTF-8 and UTF-16 LE, as Praat saves
                        non-ASCII labels) and the same alignment as JSON lines of phoneme events;
  tests/data/bad/       malformed inputs, one defect each (see the comment per fixture below).
The output is deterministic; the tests in tests/formats/ read these files.
"""
import json
import os
import re

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
CORPUS = os.path.join(ROOT, "tests", "data", "corpus")
VALID = os.path.join(ROOT, "tests", "sources", "data")
BAD = os.path.join(ROOT, "tests", "data", "bad")

SOURCE = open(os.path.join(CORPUS, "espeak_bilabial.TextGrid"), encoding="utf-8").read()

# ARPAbet -> IPA for the labels of espeak_bilabial (stress: a leading primary mark).
IPA = {"B": "b", "AA": "ɑ", "AO": "ɔ", "T": "t", "M": "m", "AY": "aɪ", "AH0": "ə", "AH": "ʌ",
       "P": "p", "K": "k", "IH": "ɪ", "N": "n"}


def to_ipa(label):
    if label == "":
        return ""
    if label in IPA:
        return IPA[label]
    base, digit = label[:-1], label[-1]
    mark = {"0": "", "1": "ˈ", "2": "ˌ"}[digit]
    return mark + IPA[base]


def parse_long(text):
    """The values of a long-format TextGrid in file order: floats, ints, strings, flags."""
    values = []
    for line in text.splitlines():
        m = re.match(r'\s*(?:.*?=\s*)?(".*"|<\w+>|[-+0-9.eE]+)\s*$', line)
        if line.strip().startswith(("item", "intervals [")) or not m:
            if "tiers?" in line:
                values.append(line.split()[-1])
            continue
        values.append(m.group(1))
    return values


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def short_format(text):
    vals = parse_long(text)
    # parse_long keeps the header strings too ("ooTextFile", "TextGrid").
    body = "\n".join(vals[2:])
    return 'File type = "ooTextFile"\nObject class = "TextGrid"\n\n' + body + "\n"


def ipa_copy(text):
    out, in_phones = [], False
    for line in text.splitlines(keepends=True):
        if 'name = "phones"' in line:
            in_phones = True
        m = re.match(r'(\s*text = ")(.*)("\s*)$', line)
        if in_phones and m:
            line = m.group(1) + to_ipa(m.group(2)) + m.group(3)
        out.append(line)
    return "".join(out)


def intervals(text, tier):
    """(xmin, xmax, label) of one tier of a long-format TextGrid."""
    block = text.split('name = "%s"' % tier)[1].split("item [")[0]
    return [(float(a), float(b), c) for a, b, c in
            re.findall(r'xmin = (\S+)\s+xmax = (\S+)\s+text = "(.*)"', block)]


def jsonl_copy(text):
    words = [w for w in intervals(text, "words") if w[2]]
    lines = ["# espeak_bilabial (tests/data/corpus) as JSON lines of phoneme events"]
    for a, b, label in intervals(text, "phones"):
        if label == "":
            lines.append(json.dumps({"phoneme": "sil", "start": a, "end": b}))
            continue
        index = next(i for i, w in enumerate(words) if w[0] <= a and b <= w[1])
        lines.append(json.dumps({"phoneme": label, "start": a, "end": b,
                                 "word": words[index][2], "word_index": index}))
    return "\n".join(lines) + "\n"


def replace_nth(text, old, new, n=1):
    """Replaces the n-th (1-based) occurrence of `old`."""
    at = -1
    for _ in range(n):
        at = text.index(old, at + 1)
    return text[:at] + new + text[at + len(old):]


def main():
    os.makedirs(VALID, exist_ok=True)
    os.makedirs(BAD, exist_ok=True)
    v = lambda name: os.path.join(VALID, name)
    b = lambda name: os.path.join(BAD, name)

    write(v("espeak_bilabial.short.TextGrid"), short_format(SOURCE).encode("utf-8"))
    write(v("espeak_bilabial.utf8bom.TextGrid"), b"\xef\xbb\xbf" + SOURCE.encode("utf-8"))
    write(v("espeak_bilabial.utf16le.TextGrid"), SOURCE.encode("utf-16-le").join([b"\xff\xfe", b""]))
    write(v("espeak_bilabial.utf16be.TextGrid"),
          b"\xfe\xff" + SOURCE.replace("\n", "\r\n").encode("utf-16-be"))
    ipa = ipa_copy(SOURCE)
    write(v("espeak_bilabial.ipa.TextGrid"), ipa.encode("utf-8"))
    write(v("espeak_bilabial.ipa.utf16le.TextGrid"), b"\xff\xfe" + ipa.encode("utf-16-le"))
    write(v("espeak_bilabial.jsonl"), jsonl_copy(SOURCE).encode("utf-8"))

    bad = {}
    # Cut off in the middle of phones interval 10 (after its xmin line).
    cut = SOURCE.index("xmax = 0.838231", SOURCE.index("intervals [10]:"))
    bad["truncated.TextGrid"] = SOURCE[:cut]
    # The `xmax = ...` line of phones interval 7 ("M") is missing.
    bad["missing_xmax.TextGrid"] = replace_nth(SOURCE, "            xmax = 0.593832\n", "", 1)
    # A time with trailing letters.
    bad["non_numeric_time.TextGrid"] = replace_nth(SOURCE, "xmax = 0.451565", "xmax = 0.45l565", 1)
    # A time that is a word.
    bad["word_for_time.TextGrid"] = replace_nth(SOURCE, "xmin = 0.323175", "xmin = later", 1)
    # The words tier declares 10 intervals and has 8: interval 9 runs into the phones tier.
    bad["size_mismatch.TextGrid"] = SOURCE.replace("intervals: size = 8", "intervals: size = 10")
    # The last tier declares 24 intervals and has 22: the file ends first.
    bad["size_mismatch_at_end.TextGrid"] = SOURCE.replace("intervals: size = 22",
                                                          "intervals: size = 24")
    # A phone label that is neither ARPAbet nor IPA.
    bad["unknown_label.TextGrid"] = SOURCE.replace('text = "AO1"', 'text = "XX1"')
    # Mixed notations: IPA file with one ARPAbet-only label.
    bad["mixed_notation.TextGrid"] = ipa.replace('text = "ˈɔ"', 'text = "AO1"')
    # Phones interval 5: xmax < xmin.
    bad["backwards_interval.TextGrid"] = replace_nth(
        SOURCE, "xmin = 0.323175\n            xmax = 0.451565",
        "xmin = 0.451565\n            xmax = 0.323175", 1)
    # Phones interval 6 starts before interval 5 ends.
    bad["overlapping_intervals.TextGrid"] = replace_nth(
        SOURCE, "xmin = 0.451565\n            xmax = 0.535782",
        "xmin = 0.40\n            xmax = 0.535782", 1)
    # A phones tier with no intervals.
    head = SOURCE[:SOURCE.index('        name = "phones"')]
    bad["empty_tier.TextGrid"] = head + ('        name = "phones"\n        xmin = 0\n'
                                         '        xmax = 1.849252\n        intervals: size = 0\n')
    # A phones tier in which every interval is empty (a tier that was never aligned).
    bad["unaligned_tier.TextGrid"] = head + (
        '        name = "phones"\n        xmin = 0\n        xmax = 1.849252\n'
        '        intervals: size = 1\n        intervals [1]:\n            xmin = 0\n'
        '            xmax = 1.849252\n            text = ""\n')
    # Two interval tiers, neither of them a phones tier.
    bad["no_phones_tier.TextGrid"] = SOURCE.replace('name = "phones"', 'name = "syllables"')
    # The words tier boundary "mom" | "a" moved: phone M (0.838231 .. 0.896281) now crosses it.
    bad["words_mismatch.TextGrid"] = SOURCE.replace(
        "xmax = 0.838231\n            text = \"mom\"", "xmax = 0.85\n            text = \"mom\"").replace(
        "xmin = 0.838231\n            xmax = 0.932608\n            text = \"a\"",
        "xmin = 0.85\n            xmax = 0.932608\n            text = \"a\"")
    # The word "a" is blanked in the words tier: its phones lie in no word.
    bad["phone_outside_words.TextGrid"] = SOURCE.replace('text = "a"', 'text = ""')
    bad["nan_time.TextGrid"] = replace_nth(SOURCE, "xmax = 1.01424", "xmax = nan", 1)
    bad["inf_time.TextGrid"] = replace_nth(SOURCE, "xmax = 1.849252", "xmax = inf", 1)
    # A label whose closing quote is missing.
    bad["unterminated_string.TextGrid"] = SOURCE.replace('text = "pie"', 'text = "pie')
    # Not UTF-8: a Latin-1 byte in a label.
    bad_utf8 = SOURCE.replace('text = "bob"', 'text = "b\u00f6b"').encode("latin-1")
    # UTF-16 without a byte-order mark.
    no_bom = SOURCE.encode("utf-16-le")

    # JSON lines.
    good = jsonl_copy(SOURCE).splitlines()
    bad["bad_json.jsonl"] = "\n".join(good[:4] + [good[4].rstrip("}")] + good[5:]) + "\n"
    bad["missing_field.jsonl"] = "\n".join(
        good[:3] + [re.sub(r', "end": [^,]+', "", good[3])] + good[4:]) + "\n"
    bad["wrong_type.jsonl"] = "\n".join(
        good[:5] + [re.sub(r'"start": ([0-9.]+)', r'"start": "\1"', good[5])] + good[6:]) + "\n"
    bad["out_of_order.jsonl"] = "\n".join(good[:6] + [good[7], good[6]] + good[8:]) + "\n"
    bad["unknown_phoneme.jsonl"] = "\n".join(
        good[:2] + [good[2].replace('"AA1"', '"QQ1"')] + good[3:]) + "\n"
    bad["word_index_backwards.jsonl"] = "\n".join(
        good[:9] + [good[9].replace('"word_index": 3', '"word_index": 1')] + good[10:]) + "\n"
    bad["backwards_event.jsonl"] = (
        '{"phoneme": "AH1", "start": 2.83, "end": 2.54, "word": "what", "word_index": 0}\n')
    bad["not_an_object.jsonl"] = '["AH1", 2.54, 2.83]\n'
    bad["only_comments.jsonl"] = "# nothing here\n\n# still nothing\n"

    for name, text in bad.items():
        write(b(name), text.encode("utf-8"))
    write(b("invalid_utf8.TextGrid"), bad_utf8)
    write(b("utf16_without_bom.TextGrid"), no_bom)


if __name__ == "__main__":
    main()
