#include "runtime/speech/espeak_synth.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>

#include "coarticulation/function_words.h"
#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_timeline.h"
#include "runtime/speech/espeak_g2p.h"
#include "runtime/speech/espeak_session.h"

namespace jali {

namespace {

// What the synthesis callback collects. One at a time: guarded by the EspeakSession lock.
struct Collected {
  std::vector<short> audio;
  struct Record {
    bool word = false;          // espeakEVENT_WORD, else espeakEVENT_PHONEME
    std::size_t sample = 0;
    int text_position = 0;      // word: 1-based code point index into the text
    std::string mnemonic;       // phoneme
  };
  std::vector<Record> records;
};
Collected* g_collected = nullptr;

int on_synth(short* wav, int n, espeak_EVENT* events) {
  Collected& c = *g_collected;
  if (wav != nullptr && n > 0) c.audio.insert(c.audio.end(), wav, wav + n);
  for (espeak_EVENT* e = events; e != nullptr && e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    if (e->type == espeakEVENT_WORD) {
      c.records.push_back({true, static_cast<std::size_t>(e->sample), e->text_position, {}});
    } else if (e->type == espeakEVENT_PHONEME) {
      char name[9] = {};
      std::memcpy(name, e->id.string, 8);  // not NUL-terminated when 8 chars long
      c.records.push_back({false, static_cast<std::size_t>(e->sample), 0, name});
    }
  }
  return 0;  // continue
}

void check_range(const SynthOptions& o, const char* what, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw InputError::at(o.source_name, 0,
                         std::string(what) + " " + std::to_string(value) + " is outside " +
                             std::to_string(lo) + ".." + std::to_string(hi));
}

void set_parameter(espeak_PARAMETER p, int value, const char* what) {
  if (espeak_SetParameter(p, value, 0) != EE_OK)
    throw EspeakError(std::string("espeak-ng: cannot set ") + what + " to " + std::to_string(value));
}

// Stress marks espeak-ng writes before a vowel: ' primary, , secondary; % and = unstressed.
bool is_stress_mark(char c) { return c == '\'' || c == ',' || c == '%' || c == '='; }

struct TraceItem {
  std::string mnemonic;  // without stress mark
  char mark = 0;         // the stress mark, 0 if none
};

// The phoneme trace: clauses on lines, words separated by spaces, phonemes by U+200C.
std::vector<TraceItem> parse_trace(std::string_view trace) {
  static constexpr std::string_view kSep = "\xE2\x80\x8C";
  std::vector<TraceItem> items;
  std::size_t i = 0;
  while (i < trace.size()) {
    std::size_t j = i;
    while (j < trace.size() && trace[j] != ' ' && trace[j] != '\n' && trace.compare(j, 3, kSep) != 0) ++j;
    std::string_view m = trace.substr(i, j - i);
    while (!m.empty() && m.front() == '(') {  // language switch mark "(fr)"
      const auto close = m.find(')');
      if (close == std::string_view::npos) break;
      m.remove_prefix(close + 1);
    }
    TraceItem item;
    while (!m.empty() && is_stress_mark(m.front())) {
      item.mark = m.front();
      m.remove_prefix(1);
    }
    if (!m.empty() && m != ";" && m.front() != '_') {
      item.mnemonic = std::string(m);
      items.push_back(std::move(item));
    }
    i = (j < trace.size() && trace.compare(j, 3, kSep) == 0) ? j + 3 : j + 1;
  }
  return items;
}

bool is_pause_mnemonic(std::string_view m) { return !m.empty() && m.front() == '_'; }

void check_options(std::string_view text, const SynthOptions& options) {
  check_espeak_text(text, options.max_text_bytes, options.source_name);
  check_range(options, "speaking rate (words per minute)", options.rate_wpm, espeakRATE_MINIMUM,
              espeakRATE_MAXIMUM);
  check_range(options, "pitch", options.pitch, 0, 100);
  check_range(options, "pitch range", options.range, 0, 100);
  check_range(options, "volume", options.volume, 0, 200);
  check_range(options, "word gap (10 ms units)", options.word_gap, 0, 1000);
}

// One espeak_Synth of `text`: its audio and events (`collected`), and its phoneme trace.
std::string run_synthesis(EspeakSession& session, std::string_view text, const SynthOptions& options,
                          Collected& collected) {
  // espeak-ng stops at NUL; other control characters are white space to us (split_words):
  // give it a copy with each C0 control replaced by a space (one byte for one, so code point
  // positions are unchanged).
  std::string z(text);
  for (char& c : z)
    if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') c = ' ';

  set_parameter(espeakRATE, options.rate_wpm, "rate");
  set_parameter(espeakPITCH, options.pitch, "pitch");
  set_parameter(espeakRANGE, options.range, "range");
  set_parameter(espeakVOLUME, options.volume, "volume");
  set_parameter(espeakWORDGAP, options.word_gap, "word gap");

  char* trace_buffer = nullptr;
  std::size_t trace_size = 0;
  FILE* trace = open_memstream(&trace_buffer, &trace_size);
  if (trace == nullptr) throw EspeakError("espeak-ng: cannot open a memory stream for its phoneme trace");
  g_collected = &collected;
  espeak_SetSynthCallback(on_synth);
  espeak_SetPhonemeTrace(espeakPHONEMES_SHOW | (0x200C << 8), trace);
  const espeak_ERROR err =
      espeak_Synth(z.c_str(), z.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, nullptr);
  session.synthesis_done();
  // No espeak_Synchronize(): in AUDIO_OUTPUT_SYNCHRONOUS mode espeak_Synth returns once the
  // whole text is synthesized, and Synchronize polls the asynchronous command fifo (1.51 reports
  // it busy forever once espeak-ng has been terminated and initialized again: a hang).
  espeak_SetPhonemeTrace(0, nullptr);
  espeak_SetSynthCallback(nullptr);
  g_collected = nullptr;
  std::fclose(trace);
  std::string trace_text(trace_buffer != nullptr ? trace_buffer : "", trace_size);
  std::free(trace_buffer);
  set_parameter(espeakRATE, espeakRATE_NORMAL, "rate");  // leave the defaults for the next user
  set_parameter(espeakWORDGAP, 0, "word gap");
  if (err != EE_OK) throw EspeakError("espeak-ng: synthesis failed (error " + std::to_string(err) + ")");
  return trace_text;
}

// A phoneme event with the input token its word event named.
struct Ph {
  std::string mnemonic;
  std::size_t start = 0;
  std::size_t end = 0;
  std::size_t token = 0;
  Stress stress = Stress::None;
  bool pause = false;
};

// The phoneme events in order (every one also kept in `events`), each ending where the next
// starts, the last at `total` samples. A ';' (linking) event gives its samples to the next one.
std::vector<Ph> phonemes_of(const Collected& collected, std::string_view text, const std::vector<TextSpan>& spans,
                            std::vector<SynthesizedSpeech::Event>& events) {
  // Code point index (1-based, what espeak-ng reports) -> byte offset.
  std::vector<std::size_t> byte_of_cp{0};
  for (std::size_t i = 0; i < text.size(); ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) byte_of_cp.push_back(i);
  auto token_at = [&](int text_position) -> std::size_t {
    const std::size_t cp = text_position < 1 ? 1 : static_cast<std::size_t>(text_position);
    const std::size_t byte = cp < byte_of_cp.size() ? byte_of_cp[cp] : text.size();
    for (std::size_t t = 0; t < spans.size(); ++t)
      if (byte < spans[t].offset + spans[t].length) return t;  // inside, or the next one after
    return spans.size() - 1;
  };

  std::vector<Ph> phs;
  std::size_t token = 0;
  // A ';' event's first sample. A sentinel, not an optional: GCC 12 warns (wrongly) that the
  // optional's value may be used uninitialized.
  constexpr std::size_t kNoLinking = static_cast<std::size_t>(-1);
  std::size_t linking_start = kNoLinking;
  for (const auto& r : collected.records) {
    if (r.word) {
      token = token_at(r.text_position);
      continue;
    }
    events.push_back({r.mnemonic, r.sample});
    if (r.mnemonic == ";") {
      if (linking_start == kNoLinking) linking_start = r.sample;
      continue;
    }
    Ph p;
    p.mnemonic = r.mnemonic;
    p.start = linking_start != kNoLinking ? linking_start : r.sample;
    p.token = token;
    p.pause = is_pause_mnemonic(r.mnemonic);
    linking_start = kNoLinking;
    phs.push_back(std::move(p));
  }
  const std::size_t total = collected.audio.size();
  for (std::size_t i = 0; i < phs.size(); ++i) phs[i].end = i + 1 < phs.size() ? phs[i + 1].start : total;
  return phs;
}

// Stress from the trace: the same phoneme list in the same order; resynchronize over a few
// items where espeak-ng's event and trace differ. Returns the phonemes it could not match.
std::size_t assign_stress(std::vector<Ph>& phs, std::string_view trace_text) {
  const std::vector<TraceItem> items = parse_trace(trace_text);
  std::size_t unmatched = 0;
  std::size_t cursor = 0;
  for (Ph& p : phs) {
    if (p.pause) continue;
    std::optional<std::size_t> hit;
    for (std::size_t k = cursor; k < items.size() && k < cursor + 4; ++k)
      if (items[k].mnemonic == p.mnemonic) {
        hit = k;
        break;
      }
    if (!hit) {
      ++unmatched;
      continue;
    }
    const char mark = items[*hit].mark;
    p.stress = mark == '\'' ? Stress::Primary : mark == ',' ? Stress::Secondary : Stress::None;
    cursor = *hit + 1;
  }
  return unmatched;
}

// The token each phoneme belongs to. A run of phonemes whose word event named token i, up to the
// event naming token j > i, belongs to tokens i..j-1; with more than one of them ("of the"),
// share the run out by each token's stand-alone phoneme count (espeak mnemonics), the last
// taking the rest.
std::vector<std::size_t> word_owners(const std::vector<Ph>& phs, EspeakSession& session, std::string_view text,
                                     const std::vector<TextSpan>& spans) {
  std::vector<std::size_t> owner(phs.size());
  for (std::size_t a = 0; a < phs.size();) {
    std::size_t b = a;
    while (b < phs.size() && phs[b].token == phs[a].token) ++b;
    const std::size_t first = phs[a].token;
    const std::size_t next = b < phs.size() ? phs[b].token : spans.size();
    std::size_t spoken = 0;
    for (std::size_t k = a; k < b; ++k) spoken += !phs[k].pause;
    if (next > first + 1 && spoken > 0) {
      std::size_t k = a;
      for (std::size_t t = first; t < next && k < b; ++t) {
        std::size_t count = b - a;  // the last token takes the rest
        if (t + 1 < next) {
          const PlannedWord w =
              translate_word(session, text.substr(spans[t].offset, spans[t].length), spans[t].offset);
          count = w.espeak.empty() ? 0 : 1 + static_cast<std::size_t>(std::count(w.espeak.begin(), w.espeak.end(), '_'));
        }
        for (std::size_t taken = 0; k < b && taken < count;) {
          owner[k] = t;
          taken += !phs[k].pause;
          ++k;
        }
      }
      for (; k < b; ++k) owner[k] = next - 1;
    } else {
      for (std::size_t k = a; k < b; ++k) owner[k] = first;
    }
    a = b;
  }
  return owner;
}

std::optional<PhonemeSpelling> spelling_of(const Ph& p) {
  std::string spelled;
  if (p.stress == Stress::Primary) spelled += '\'';
  if (p.stress == Stress::Secondary) spelled += ',';
  spelled += p.mnemonic;
  auto spelling = from_espeak(spelled);
  if (!spelling && p.mnemonic.size() > 1 && p.mnemonic.back() == ':')  // as in append_espeak_phonemes
    spelling = from_espeak(spelled.substr(0, spelled.size() - 1));
  return spelling;
}

// The timeline of `out.speech`: contiguous, pauses merged, two-phoneme spellings split; words
// from the owners' tokens.
void build_speech(const std::vector<Ph>& phs, const std::vector<std::size_t>& owner, std::string_view text,
                  const std::vector<TextSpan>& spans, SynthesizedSpeech& out) {
  const double rate = out.sample_rate;
  PhonemeTimeline timeline(MediaTime{0.0});
  std::vector<std::uint32_t> word_of_token(spans.size(), PhonemeEvent::kNoWord);
  for (std::size_t i = 0; i < phs.size(); ++i) {
    const Ph& p = phs[i];
    const MediaTime start{static_cast<double>(p.start) / rate};
    const MediaTime end{static_cast<double>(p.end) / rate};
    if (p.end <= p.start) {
      ++out.zero_length;
      continue;
    }
    if (p.pause) {
      timeline.add_pause(Phoneme::Silence, start, end);
      continue;
    }
    const std::optional<PhonemeSpelling> spelling = spelling_of(p);
    if (!spelling) {
      out.unmapped.push_back(p.mnemonic);
      timeline.add_pause(Phoneme::Silence, start, end);
      continue;
    }
    const std::size_t t = owner[i];
    if (word_of_token[t] == PhonemeEvent::kNoWord) {
      word_of_token[t] = static_cast<std::uint32_t>(out.speech.words.size());
      WordInterval w;
      w.text = std::string(text.substr(spans[t].offset, spans[t].length));
      w.start = start;
      w.destressed = is_function_word(word_key(w.text));
      out.speech.words.push_back(std::move(w));
    }
    out.speech.words[word_of_token[t]].end = end;
    timeline.add_spelling(*spelling, start, end, word_of_token[t]);
  }
  timeline.fill_to(out.speech.duration);
  out.speech.phonemes = std::move(timeline).finish(out.speech.words);
}

}  // namespace

SynthesizedSpeech synthesize(std::string_view text, const SynthOptions& options) {
  check_options(text, options);
  const std::vector<TextSpan> spans = split_words(text);

  SynthesizedSpeech out;
  EspeakSession session;
  session.set_voice(options.voice);
  out.sample_rate = session.sample_rate();
  out.speech.notation = "espeak";
  if (spans.empty()) return out;

  Collected collected;
  const std::string trace_text = run_synthesis(session, text, options, collected);
  const std::size_t total = collected.audio.size();
  out.samples.resize(total);
  for (std::size_t i = 0; i < total; ++i) out.samples[i] = static_cast<float>(collected.audio[i]) / 32768.0f;
  out.speech.duration = MediaTime{static_cast<double>(total) / out.sample_rate};

  std::vector<Ph> phs = phonemes_of(collected, text, spans, out.events);
  out.stress_unmatched = assign_stress(phs, trace_text);
  build_speech(phs, word_owners(phs, session, text, spans), text, spans, out);
  return out;
}

}  // namespace jali
