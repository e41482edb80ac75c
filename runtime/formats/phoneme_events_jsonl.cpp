#include "runtime/formats/phoneme_events_jsonl.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "coarticulation/function_words.h"
#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/stated_stress.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_timeline.h"
#include "runtime/formats/text_decoding.h"

namespace jali {

namespace {

using nlohmann::json;

std::string_view trim(std::string_view s) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", t);
  return buf;
}

// "string \"2.5\"", "number 3", "null", "array of 2 values": what a field holds, for messages.
// Bounded work whatever the value: containers are not serialized (a deeply nested one would
// recurse), long strings are cut before they are quoted.
std::string found(const json& v) {
  if (v.is_array() || v.is_object())
    return std::string(v.type_name()) + " of " + std::to_string(v.size()) + (v.size() == 1 ? " value" : " values");
  if (v.is_null()) return "null";
  std::string text = v.is_string() ? json(v.get_ref<const std::string&>().substr(0, 41)).dump() : v.dump();
  if (text.size() > 40) text = text.substr(0, 40) + "...";
  return std::string(v.type_name()) + " " + text;
}

// Deeper lines are refused before they are built: a phoneme event is one flat object, and
// nothing that reads or reports a value should have to walk tens of thousands of levels.
constexpr int kMaxNesting = 64;

std::string expected_field(const char* name, const char* what, const json& v) {
  return std::string("field \"") + name + "\": expected " + what + ", found " + found(v);
}

const json* field(const json& j, const char* name) {
  const auto it = j.find(name);
  return it == j.end() ? nullptr : &*it;
}

// Apple notation (paper Table 4) writes stress as a leading digit: "1UX" in Appendix A.1.
std::optional<PhonemeSpelling> from_apple_label(std::string_view label) {
  Stress stress = Stress::None;
  if (!label.empty() && label.front() >= '0' && label.front() <= '2') {
    stress = static_cast<Stress>(label.front() - '0');
    label.remove_prefix(1);
  }
  const std::optional<Phoneme> p = from_apple(label);
  if (!p || (stress != Stress::None && !is(*p, kVowel))) return std::nullopt;
  PhonemeSpelling s;
  s.items[0] = {*p, stress};
  s.count = 1;
  return s;
}

const char* example_of(LabelNotation n) {
  switch (n) {
    case LabelNotation::Arpabet: return "an ARPAbet phone such as \"AH1\" or \"HH\"";
    case LabelNotation::Ipa: return "an IPA phone such as \"ə\" or \"tʃ\"";
    case LabelNotation::Espeak: return "an espeak-ng mnemonic such as \"aI\" or \"tS\"";
    case LabelNotation::Apple: return "a Table 4 symbol such as \"1UX\" or \"m\"";
  }
  return "";
}

// Reads the line's object into `out`; returns "" or the error.
std::string read_event(const json& j, PhonemeEventLine& out) {
  LabelNotation notation = LabelNotation::Arpabet;
  if (const json* n = field(j, "notation")) {
    const std::string v = n->is_string() ? n->get<std::string>() : std::string();
    if (v == "arpabet") notation = LabelNotation::Arpabet;
    else if (v == "ipa") notation = LabelNotation::Ipa;
    else if (v == "espeak") notation = LabelNotation::Espeak;
    else if (v == "apple") notation = LabelNotation::Apple;
    else return expected_field("notation", "\"arpabet\", \"ipa\", \"espeak\" or \"apple\"", *n);
  }

  const json* ph = field(j, "phoneme");
  if (!ph) return "expected field \"phoneme\" (a phoneme label), found none";
  if (!ph->is_string()) return expected_field("phoneme", "a string (phoneme label)", *ph);
  const std::string label_text = ph->get<std::string>();
  const std::string_view label = trim(label_text);

  double t[2] = {0.0, 0.0};
  const char* names[2] = {"start", "end"};
  for (int i = 0; i < 2; ++i) {
    const json* v = field(j, names[i]);
    if (!v) return std::string("expected field \"") + names[i] + "\" (seconds), found none";
    if (!v->is_number()) return expected_field(names[i], "a number (seconds)", *v);
    t[i] = v->get<double>();
    if (!std::isfinite(t[i]) || t[i] < 0.0)
      return expected_field(names[i], "a finite time >= 0 (seconds)", *v);
  }
  if (!(t[1] > t[0]))
    return "expected \"end\" > \"start\", found start " + seconds(t[0]) + ", end " + seconds(t[1]) +
           (t[1] < t[0] ? " (ends before it starts)" : " (empty event)");

  PhonemeSpelling spelling;
  const bool pause = is_pause_label(label);
  if (pause) {
    spelling.items[0] = {Phoneme::Silence, Stress::None};
    spelling.count = 1;
  } else {
    std::optional<PhonemeSpelling> s;
    switch (notation) {
      case LabelNotation::Arpabet: s = from_arpabet(label); break;
      case LabelNotation::Ipa: s = from_ipa(label); break;
      case LabelNotation::Espeak: s = from_espeak(label); break;
      case LabelNotation::Apple: s = from_apple_label(label); break;
    }
    if (!s)
      return "unknown phoneme \"" + std::string(label) + "\": expected " + example_of(notation) +
             " (notation " + (field(j, "notation") ? field(j, "notation")->get<std::string>()
                                                   : std::string("arpabet, the default")) +
             ") or a pause (\"\", sil, sp, spn)";
    spelling = *s;
  }

  if (const json* st = field(j, "stress")) {
    if (!st->is_number_integer() || st->get<long long>() < 0 || st->get<long long>() > 2)
      return expected_field("stress", "0, 1 or 2", *st);
    const auto stress = static_cast<Stress>(st->get<int>());
    // The rule every input shares (coarticulation/stated_stress.h).
    switch (apply_stated_stress(notation, label, stress, spelling)) {
      case StatedStress::Applied: break;
      case StatedStress::NotAVowel:
        return "field \"stress\": expected 0 for \"" + std::string(label) +
               "\" (only vowels carry stress), found " + std::to_string(st->get<int>());
      case StatedStress::NoSuchPhoneme:
        return "unknown phoneme \"" + std::string(label) + std::to_string(static_cast<int>(stress)) +
               "\" (label with its \"stress\"): expected " + example_of(notation);
      case StatedStress::ContradictsLabel:
        return "field \"stress\": expected " + std::to_string(static_cast<int>(spelled_stress(spelling))) +
               " as the label \"" + std::string(label) + "\" says, found " + std::to_string(st->get<int>());
    }
  }

  if (const json* wi = field(j, "word_index"); wi && !wi->is_null()) {
    if (!wi->is_number_integer() || wi->get<long long>() < 0)
      return expected_field("word_index", "a whole number >= 0", *wi);
    out.word_index = wi->get<std::uint64_t>();
  }
  if (const json* w = field(j, "word"); w && !w->is_null()) {
    if (!w->is_string()) return expected_field("word", "a string", *w);
    out.word = w->get<std::string>();
    if (!out.word_index && !pause)
      return "field \"word\" needs \"word_index\" (the word's number, which tells repeated "
             "words apart), found none";
  }
  const char* flags[3] = {"destressed", "word_first", "word_last"};
  std::optional<bool>* slots[3] = {&out.destressed, &out.word_first, &out.word_last};
  for (int i = 0; i < 3; ++i) {
    if (const json* f = field(j, flags[i]); f && !f->is_null()) {
      if (!f->is_boolean()) return expected_field(flags[i], "true or false", *f);
      *slots[i] = f->get<bool>();
    }
  }

  // "stress_known": false says the source did not know the lexical stress (a recognizer): the
  // label's digit is then only a spelling, and the JA/LI estimator measures the vowel.
  bool stress_known = true;
  if (const json* k = field(j, "stress_known"); k && !k->is_null()) {
    if (!k->is_boolean()) return expected_field("stress_known", "true or false", *k);
    stress_known = k->get<bool>();
    if (!stress_known && field(j, "stress"))
      return "field \"stress_known\": false contradicts the stated \"stress\" (leave one out)";
  }

  const bool destressed = !pause && (out.destressed ? *out.destressed
                                                    : (!out.word.empty() &&
                                                       is_function_word(word_key(out.word))));
  const MediaTime start{t[0]};
  const MediaTime end{t[1]};
  const MediaTime inner{t[0] + split_fraction(spelling) * (t[1] - t[0])};
  for (int i = 0; i < spelling.count; ++i) {
    PhonemeEvent& e = out.events[static_cast<std::size_t>(i)];
    e.phoneme = spelling.items[static_cast<std::size_t>(i)].phoneme;
    e.stress = spelling.items[static_cast<std::size_t>(i)].stress;
    e.start = i == 0 ? start : inner;
    e.end = i + 1 == spelling.count ? end : inner;
    e.destressed_word = destressed;
    e.stress_known = stress_known;
  }
  out.count = spelling.count;
  out.is_event = true;
  return {};
}

}  // namespace

std::string parse_phoneme_event_line(std::string_view line, PhonemeEventLine& out) {
  out = PhonemeEventLine{};
  line = trim(line);
  if (line.empty() || line.front() == '#') return {};
  json j;
  bool too_deep = false;
  try {
    j = json::parse(line, [&too_deep](int depth, json::parse_event_t, json&) {
      if (depth > kMaxNesting) {
        too_deep = true;
        return false;  // drop what is below; the line is refused after the parse
      }
      return true;
    });
  } catch (const json::exception& e) {  // parse_error, or out_of_range for e.g. 1e999
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line 1,
    // column 7: syntax error while parsing ..."; keep from "column".
    std::string what = e.what();
    if (const auto at = what.find("column"); at != std::string::npos) what = what.substr(at);
    return "expected one JSON object per line, found invalid JSON (" + what + ")";
  }
  if (too_deep)
    return "expected a flat JSON object, found values nested more than " + std::to_string(kMaxNesting) +
           " levels deep";
  if (!j.is_object())
    return "expected a JSON object {\"phoneme\": ..., \"start\": ..., \"end\": ...}, found " +
           found(j);
  try {
    return read_event(j, out);
  } catch (const json::exception& e) {  // a number out of range for get<>: report, never crash
    return std::string("expected a valid phoneme event, found a value nlohmann-json rejects (") +
           e.what() + ")";
  }
}

AlignedSpeech parse_phoneme_events_jsonl(std::string_view text, const std::string& origin) {
  AlignedSpeech out;
  out.notation = "jsonl";
  PhonemeTimeline timeline(MediaTime{0.0});

  struct StatedFlags {  // word_first / word_last a line states, checked once words are complete
    std::size_t event;
    int count;
    std::optional<bool> first, last;
    long line;
  };
  std::vector<StatedFlags> stated;
  std::vector<long> word_line;  // first line of each word, for messages
  std::optional<std::uint64_t> last_index;
  double previous_end = 0.0;
  long previous_line = 0;
  long line_number = 0;
  bool any = false;

  PhonemeEventLine parsed;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    if (std::string error = parse_phoneme_event_line(line, parsed); !error.empty())
      throw InputError::at(origin, line_number, error);
    if (!parsed.is_event) continue;
    any = true;

    const PhonemeEvent& first = parsed.events[0];
    const PhonemeEvent& final = parsed.events[static_cast<std::size_t>(parsed.count - 1)];
    if (first.start.seconds < previous_end - kBoundaryTolerance)
      throw InputError::at(origin, line_number,
                           "expected events in time order, found one that starts at " +
                               seconds(first.start.seconds) + " s, before the event on line " +
                               std::to_string(previous_line) + " ends (" + seconds(previous_end) +
                               " s)");
    previous_end = final.end.seconds;
    previous_line = line_number;

    if (is(first.phoneme, kPause)) {
      timeline.add_pause(first.phoneme, first.start, final.end);
      continue;
    }

    std::uint32_t word = PhonemeEvent::kNoWord;
    if (parsed.word_index) {
      if (last_index && *parsed.word_index == *last_index) {
        WordInterval& w = out.words.back();
        if (!parsed.word.empty() && !w.text.empty() && parsed.word != w.text)
          throw InputError::at(origin, line_number,
                               "expected word \"" + w.text + "\" for word_index " +
                                   std::to_string(*parsed.word_index) + " (as on line " +
                                   std::to_string(word_line.back()) + "), found \"" + parsed.word +
                                   "\"");
        if (w.text.empty()) w.text = parsed.word;
        // The word's first line decides (explicitly or by the function-word list).
        if (parsed.destressed && *parsed.destressed != w.destressed)
          throw InputError::at(origin, line_number,
                               "field \"destressed\": expected " +
                                   std::string(w.destressed ? "true" : "false") +
                                   " as the word's first line (line " +
                                   std::to_string(word_line.back()) + ") decided, found " +
                                   (*parsed.destressed ? "true" : "false"));
        w.end = final.end;
      } else if (!last_index || *parsed.word_index > *last_index) {
        WordInterval w;
        w.text = parsed.word;
        w.start = first.start;
        w.end = final.end;
        w.destressed = first.destressed_word;
        out.words.push_back(std::move(w));
        word_line.push_back(line_number);
        last_index = parsed.word_index;
      } else {
        throw InputError::at(origin, line_number,
                             "expected word_index " + std::to_string(*last_index) +
                                 " or greater (words in order), found " +
                                 std::to_string(*parsed.word_index));
      }
      word = static_cast<std::uint32_t>(out.words.size() - 1);
    }
    PhonemeSpelling s;
    s.count = parsed.count;
    for (int i = 0; i < parsed.count; ++i)
      s.items[static_cast<std::size_t>(i)] = {parsed.events[static_cast<std::size_t>(i)].phoneme,
                                              parsed.events[static_cast<std::size_t>(i)].stress};
    timeline.add_spelling(s, first.start, final.end, word, first.stress_known);
    if (parsed.word_first || parsed.word_last)
      stated.push_back({timeline.size() - static_cast<std::size_t>(parsed.count), parsed.count,
                        parsed.word_first, parsed.word_last, line_number});
  }
  if (!any) throw InputError::at(origin, 0, "expected phoneme events (JSON lines), found none");
  if (!timeline.has_phoneme())
    throw InputError::at(origin, 0, "expected phonemes, found only pauses");
  out.duration = timeline.end();
  out.phonemes = std::move(timeline).finish(out.words);

  for (const StatedFlags& f : stated) {
    const PhonemeEvent& a = out.phonemes[f.event];
    const PhonemeEvent& b = out.phonemes[f.event + static_cast<std::size_t>(f.count) - 1];
    auto check = [&](const char* name, std::optional<bool> said, bool is) {
      if (said && *said != is)
        throw InputError::at(origin, f.line,
                             std::string("field \"") + name + "\": expected " +
                                 (is ? "true" : "false") + " (from the word_index of the lines "
                                 "around it), found " + (*said ? "true" : "false"));
    };
    check("word_first", f.first, a.word != PhonemeEvent::kNoWord && a.word_first);
    check("word_last", f.last, b.word != PhonemeEvent::kNoWord && b.word_last);
  }
  return out;
}

AlignedSpeech read_phoneme_events_jsonl_file(const std::string& path) {
  return parse_phoneme_events_jsonl(decode_text(read_file_bytes(path), path).utf8, path);
}

}  // namespace jali
