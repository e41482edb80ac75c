#include "runtime/formats/textgrid_reader.h"

#include <array>
#include <cstdio>
#include <optional>

#include "coarticulation/function_words.h"
#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_timeline.h"
#include "runtime/formats/text_decoding.h"

namespace jali {

namespace {

std::string lower_ascii(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::string_view trim(std::string_view s) {
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", t);
  return buf;
}

std::string quoted(std::string_view s) { return "\"" + std::string(s) + "\""; }

enum class TierRole { Phones, Words, Other };

// Tier names are matched case-insensitively; MFA names the tiers of a multi-speaker file
// "<speaker> - words" and "<speaker> - phones", so only the part after the last " - " counts.
TierRole role_of(const std::string& name) {
  std::string n = lower_ascii(trim(name));
  if (const auto dash = n.rfind(" - "); dash != std::string::npos)
    n = std::string(trim(std::string_view(n).substr(dash + 3)));
  static constexpr std::array<std::string_view, 6> kPhones = {"phones",   "phone",   "phonemes",
                                                              "phoneme",  "segments", "segment"};
  static constexpr std::array<std::string_view, 2> kWords = {"words", "word"};
  for (std::string_view p : kPhones)
    if (n == p) return TierRole::Phones;
  for (std::string_view w : kWords)
    if (n == w) return TierRole::Words;
  return TierRole::Other;
}

std::string tier_list(const TextGrid& grid) {
  std::string s;
  for (const TextGridTier& t : grid.tiers) {
    if (!s.empty()) s += ", ";
    s += (t.kind == TextGridTier::Kind::Interval ? "IntervalTier " : "TextTier ") + quoted(t.name);
  }
  return s.empty() ? "no tiers" : s;
}

struct Tiers {
  const TextGridTier* phones = nullptr;
  const TextGridTier* words = nullptr;  // optional
};

Tiers pick_tiers(const TextGrid& grid, const std::string& origin) {
  Tiers t;
  std::vector<const TextGridTier*> interval_tiers;
  for (const TextGridTier& tier : grid.tiers) {
    if (tier.kind != TextGridTier::Kind::Interval) continue;
    interval_tiers.push_back(&tier);
    const TierRole role = role_of(tier.name);
    const TextGridTier*& slot = role == TierRole::Phones ? t.phones : t.words;
    if (role == TierRole::Other) continue;
    if (slot)
      throw InputError::at(origin, tier.line,
                           "expected one " + std::string(role == TierRole::Phones ? "phones" : "words") +
                               " tier (one speaker per file), found a second one: tier " +
                               quoted(slot->name) + " and tier " + quoted(tier.name));
    slot = &tier;
  }
  if (!t.phones && interval_tiers.size() == 1 && interval_tiers[0] != t.words)
    t.phones = interval_tiers[0];
  if (!t.phones)
    throw InputError::at(origin, 0,
                         "expected an IntervalTier named \"phones\" (as Montreal Forced Aligner "
                         "writes), or a single IntervalTier, found " + tier_list(grid));
  return t;
}

// Intervals of a tier we use: non-empty, forward, in order, not overlapping, inside the grid.
void check_tier_times(const TextGrid& grid, const TextGridTier& tier, const std::string& origin) {
  if (tier.intervals.empty())
    throw InputError::at(origin, tier.line,
                         "expected intervals in tier " + quoted(tier.name) +
                             ", found an empty tier (intervals: size = 0)");
  for (std::size_t k = 0; k < tier.intervals.size(); ++k) {
    const TextGridInterval& iv = tier.intervals[k];
    const std::string which =
        "interval " + std::to_string(k + 1) + " of tier " + quoted(tier.name);
    if (!(iv.xmax > iv.xmin))
      throw InputError::at(origin, iv.line,
                           which + ": expected xmax > xmin, found xmin = " + seconds(iv.xmin) +
                               ", xmax = " + seconds(iv.xmax) +
                               (iv.xmax < iv.xmin ? " (ends before it starts)" : " (empty interval)"));
    if (k > 0 && iv.xmin < tier.intervals[k - 1].xmax - kBoundaryTolerance)
      throw InputError::at(origin, iv.line,
                           which + ": expected it to start at or after the end of interval " +
                               std::to_string(k) + " (" + seconds(tier.intervals[k - 1].xmax) +
                               " s), found xmin = " + seconds(iv.xmin) + " (overlapping intervals)");
    if (iv.xmin < grid.xmin - kBoundaryTolerance || iv.xmax > grid.xmax + kBoundaryTolerance)
      throw InputError::at(origin, iv.line,
                           which + ": expected times within the TextGrid's " + seconds(grid.xmin) +
                               " .. " + seconds(grid.xmax) + " s, found " + seconds(iv.xmin) +
                               " .. " + seconds(iv.xmax));
  }
}

enum class Notation { Arpabet, Ipa };

// Per file: ARPAbet unless some label is not ARPAbet but is IPA. Returns that label's interval
// (for messages) through `evidence`.
Notation detect_notation(const TextGridTier& phones, const std::string& origin,
                         std::size_t& evidence) {
  for (std::size_t k = 0; k < phones.intervals.size(); ++k) {
    const TextGridInterval& iv = phones.intervals[k];
    const std::string_view label = trim(iv.text);
    if (is_pause_label(label) || from_arpabet(label)) continue;
    if (from_ipa(label)) {
      evidence = k;
      return Notation::Ipa;
    }
    throw InputError::at(origin, iv.text_line,
                         "unknown phoneme label " + quoted(label) + " (interval " +
                             std::to_string(k + 1) + " of tier " + quoted(phones.name) +
                             "): expected an ARPAbet phone (e.g. \"AH1\", \"HH\"), an IPA phone "
                             "(e.g. \"ə\", \"tʃ\") or a pause (\"\", sil, sp, spn)");
  }
  return Notation::Arpabet;
}

}  // namespace

AlignedSpeech aligned_speech_from_textgrid(const TextGrid& grid, const std::string& origin) {
  const Tiers tiers = pick_tiers(grid, origin);
  const TextGridTier& phones = *tiers.phones;
  check_tier_times(grid, phones, origin);
  if (tiers.words) check_tier_times(grid, *tiers.words, origin);

  AlignedSpeech out;
  std::size_t evidence = 0;
  const Notation notation = detect_notation(phones, origin, evidence);
  out.notation = notation == Notation::Ipa ? "ipa" : "arpabet";

  // Words: the non-pause intervals of the words tier, in order.
  std::vector<std::uint32_t> word_of_interval;
  if (tiers.words) {
    for (const TextGridInterval& iv : tiers.words->intervals) {
      if (is_pause_label(iv.text)) {
        word_of_interval.push_back(PhonemeEvent::kNoWord);
        continue;
      }
      word_of_interval.push_back(static_cast<std::uint32_t>(out.words.size()));
      WordInterval w;
      w.text = std::string(trim(iv.text));
      w.start = MediaTime{iv.xmin};
      w.end = MediaTime{iv.xmax};
      w.destressed = is_function_word(word_key(w.text));
      out.words.push_back(std::move(w));
    }
  }

  PhonemeTimeline timeline(MediaTime{grid.xmin});
  std::size_t w = 0;  // words-tier interval the walk has reached
  for (std::size_t k = 0; k < phones.intervals.size(); ++k) {
    const TextGridInterval& iv = phones.intervals[k];
    const std::string_view label = trim(iv.text);
    const MediaTime start{iv.xmin};
    const MediaTime end{iv.xmax};
    if (is_pause_label(label)) {
      timeline.add_pause(Phoneme::Silence, start, end);
      continue;
    }
    const std::optional<PhonemeSpelling> spelling =
        notation == Notation::Ipa ? from_ipa(label) : from_arpabet(label);
    const std::string which = "phone " + quoted(label) + " (interval " + std::to_string(k + 1) +
                              " of tier " + quoted(phones.name) + ", " + seconds(iv.xmin) +
                              " .. " + seconds(iv.xmax) + " s)";
    if (!spelling)
      throw InputError::at(
          origin, iv.text_line,
          "unknown phoneme label " + quoted(label) + " (interval " + std::to_string(k + 1) +
              " of tier " + quoted(phones.name) + "): expected an IPA phone like the rest of " +
              "this file (interval " + std::to_string(evidence + 1) + ", " +
              quoted(trim(phones.intervals[evidence].text)) + ", is IPA and not ARPAbet)");

    std::uint32_t word = PhonemeEvent::kNoWord;
    if (tiers.words) {
      const auto& wi = tiers.words->intervals;
      while (w < wi.size() && wi[w].xmax <= iv.xmin + kBoundaryTolerance) ++w;
      if (w == wi.size())
        throw InputError::at(origin, iv.line,
                             which + " lies after the end of the words tier (" +
                                 seconds(wi.back().xmax) + " s): expected every phone inside a word");
      const TextGridInterval& wiv = wi[w];
      if (wiv.xmin > iv.xmin + kBoundaryTolerance)
        throw InputError::at(origin, iv.line,
                             which + " starts where the words tier has no interval: expected "
                             "every phone inside a word");
      if (iv.xmax > wiv.xmax + kBoundaryTolerance) {
        const std::string next =
            w + 1 < wi.size() ? " into " + quoted(trim(wi[w + 1].text)) + " (line " +
                                    std::to_string(wi[w + 1].line) + ")"
                              : std::string();
        throw InputError::at(origin, iv.line,
                             which + " crosses the end of word " + quoted(trim(wiv.text)) +
                                 " at " + seconds(wiv.xmax) + " s" + next +
                                 ": expected the words and phones tiers to share boundaries");
      }
      word = word_of_interval[w];
      if (word == PhonemeEvent::kNoWord)
        throw InputError::at(origin, iv.line,
                             which + " lies in no word: the words tier has an empty interval "
                             "there (line " + std::to_string(wiv.line) +
                                 "); expected every phone inside a word");
    }
    timeline.add_spelling(*spelling, start, end, word);
  }
  timeline.fill_to(MediaTime{grid.xmax});
  if (!timeline.has_phoneme())
    throw InputError::at(origin, phones.line,
                         "expected phoneme labels in tier " + quoted(phones.name) +
                             ", found only pauses (" + std::to_string(phones.intervals.size()) +
                             " interval(s)): the tier was never aligned?");
  out.duration = MediaTime{grid.xmax};
  out.phonemes = std::move(timeline).finish(out.words);
  return out;
}

AlignedSpeech parse_textgrid(std::string_view utf8_text, const std::string& origin) {
  return aligned_speech_from_textgrid(parse_textgrid_structure(utf8_text, origin), origin);
}

AlignedSpeech read_textgrid_file(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  if (bytes.rfind("ooBinaryFile", 0) == 0)
    throw InputError::at(path, 0,
                         "expected a Praat text file, found a binary TextGrid (ooBinaryFile): "
                         "save it from Praat with \"Save as text file...\"");
  return parse_textgrid(decode_text(bytes, path).utf8, path);
}

}  // namespace jali
