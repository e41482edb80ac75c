#include "runtime/speech/speech_from_audio.h"

#include <pocketsphinx.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "coarticulation/function_words.h"
#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "runtime/pipeline/speech_fit.h"
#include "runtime/speech/espeak_g2p.h"

namespace jali::speech {

namespace {

bool is_cmudict_vowel(const std::string& phone) {
  static const std::set<std::string> kVowels = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER",
                                                "EY", "IH", "IY", "OW", "OY", "UH", "UW"};
  return kVowels.contains(phone);
}

// The G2P's reading of one vowel: its stress, and whether it is reduced (a schwa).
struct VowelReading {
  Stress stress = Stress::None;
  bool reduced = true;
};

// The dictionary pronunciation as phonemes of ours, its vowels read as `readings` says (one
// entry per vowel, in order). The dictionary has no stress marks and one symbol, AH, for both
// the schwa of "about" (AH0 -> AX) and the vowel of "cup" (AH1 -> UX): the G2P's vowel decides.
// A vowel count that differs from the G2P's is mapped proportionally (vowel i of n takes the
// reading of vowel i*m/n of m); without readings every vowel is unstressed.
std::vector<StressedPhoneme> pronunciation(const std::vector<std::string>& phones,
                                           const std::vector<VowelReading>& readings) {
  std::size_t vowels = 0;
  for (const auto& p : phones) vowels += is_cmudict_vowel(p);
  std::vector<StressedPhoneme> out;
  std::size_t v = 0;
  for (const auto& p : phones) {
    std::string label = p;
    if (is_cmudict_vowel(p)) {
      VowelReading r;
      if (!readings.empty()) {
        const std::size_t k =
            readings.size() == vowels ? v : v * readings.size() / std::max<std::size_t>(vowels, 1);
        r = readings[std::min(k, readings.size() - 1)];
      }
      Stress s = r.stress;
      if (p == "AH") s = r.reduced ? Stress::None : (s == Stress::None ? Stress::Primary : s);
      label += static_cast<char>('0' + static_cast<int>(s));
      ++v;
    }
    const auto spelled = from_arpabet(label);
    if (!spelled) continue;  // not a CMUdict phone (the dictionary is the model's: cannot happen)
    for (int i = 0; i < spelled->count; ++i) out.push_back(spelled->items[i]);
  }
  return out;
}

std::vector<AlignmentWord> alignment_words(const std::vector<RecognizedWord>& words, bool espeak_stress) {
  std::vector<AlignmentWord> out(words.size());
  std::vector<PlannedWord> planned;
  if (espeak_stress && !words.empty()) {
    std::string text;
    for (const auto& w : words) text += w.text + ' ';
    planned = text_to_phonemes(text);
  }
  const bool matched = planned.size() == words.size();
  for (std::size_t i = 0; i < words.size(); ++i) {
    std::vector<VowelReading> readings;
    const bool destressed = matched ? planned[i].destressed : is_function_word(word_key(words[i].text));
    if (matched)
      for (const StressedPhoneme& p : planned[i].phonemes)
        if (is(p.phoneme, kVowel))
          readings.push_back({destressed ? Stress::None : p.stress, destressed || p.phoneme == Phoneme::AX});
    out[i].text = words[i].text;
    out[i].phonemes = pronunciation(words[i].phones, readings);
    out[i].destressed = destressed;
  }
  return out;
}

// The word search's own times when alignment fails: each word's span cut evenly among its
// phonemes, pauses between words.
AlignedSpeech segment_evenly(const std::vector<RecognizedWord>& words,
                             const std::vector<AlignmentWord>& aligned, double duration) {
  AlignedSpeech out;
  out.notation = "arpabet";
  out.duration = MediaTime{duration};
  double t = 0.0;
  auto pause_to = [&](double end) {
    if (end <= t) return;
    PhonemeEvent e;
    e.start = MediaTime{t};
    e.end = MediaTime{end};
    out.phonemes.push_back(e);
    t = end;
  };
  for (std::size_t w = 0; w < words.size(); ++w) {
    const double start = std::clamp(words[w].start.seconds, t, duration);
    const double end = std::clamp(words[w].end.seconds, start, duration);
    pause_to(start);
    WordInterval wi{words[w].text, MediaTime{start}, MediaTime{end}, aligned[w].destressed};
    const auto& ph = aligned[w].phonemes;
    for (std::size_t i = 0; i < ph.size(); ++i) {
      PhonemeEvent e;
      e.phoneme = ph[i].phoneme;
      e.stress = ph[i].stress;
      e.start = MediaTime{start + (end - start) * static_cast<double>(i) / ph.size()};
      e.end = MediaTime{start + (end - start) * static_cast<double>(i + 1) / ph.size()};
      e.word = static_cast<std::uint32_t>(out.words.size());
      e.word_first = i == 0;
      e.word_last = i + 1 == ph.size();
      e.destressed_word = wi.destressed;
      if (e.end.seconds > e.start.seconds) out.phonemes.push_back(e);
    }
    t = std::max(t, end);
    out.words.push_back(std::move(wi));
  }
  pause_to(duration);
  return out;
}

struct Span {
  double start = 0.0;
  double end = 0.0;
};

// `base` with the time in `spans` (sorted, disjoint, on event boundaries of base) taken from
// `phones` instead; words with no phoneme left are dropped and the rest renumbered.
AlignedSpeech splice(const AlignedSpeech& base, const std::vector<Span>& spans, const AlignedSpeech& phones) {
  AlignedSpeech out;
  out.notation = base.notation;
  out.duration = base.duration;
  auto push = [&](PhonemeEvent e) {
    if (!(e.end.seconds > e.start.seconds)) return;
    if (!out.phonemes.empty() && e.phoneme == Phoneme::Silence &&
        out.phonemes.back().phoneme == Phoneme::Silence) {
      out.phonemes.back().end = e.end;
      return;
    }
    out.phonemes.push_back(e);
  };
  std::size_t s = 0;
  for (const PhonemeEvent& e : base.phonemes) {
    while (s < spans.size() && spans[s].end <= e.start.seconds) ++s;
    const bool inside =
        s < spans.size() && e.start.seconds >= spans[s].start && e.end.seconds <= spans[s].end;
    if (!inside) {
      push(e);
      continue;
    }
    if (e.start.seconds == spans[s].start) {
      // The phones over the span, contiguous: time they leave uncovered is a pause.
      double t = spans[s].start;
      auto pause_to = [&](double end) {
        PhonemeEvent pause;
        pause.start = MediaTime{t};
        pause.end = MediaTime{end};
        push(pause);
        t = std::max(t, end);
      };
      for (const PhonemeEvent& p : phones.phonemes) {
        if (p.end.seconds <= t || p.start.seconds >= spans[s].end) continue;
        if (p.start.seconds > t) pause_to(p.start.seconds);
        PhonemeEvent c = p;
        c.start = MediaTime{t};
        c.end = MediaTime{std::min(p.end.seconds, spans[s].end)};
        c.word = PhonemeEvent::kNoWord;
        c.word_first = c.word_last = c.destressed_word = false;
        push(c);
        t = c.end.seconds;
      }
      pause_to(spans[s].end);
    }
  }
  // Renumber the words that kept phonemes.
  std::vector<std::uint32_t> renumber(base.words.size(), PhonemeEvent::kNoWord);
  for (PhonemeEvent& e : out.phonemes) {
    if (e.word == PhonemeEvent::kNoWord || e.word >= base.words.size()) continue;
    if (renumber[e.word] == PhonemeEvent::kNoWord) {
      renumber[e.word] = static_cast<std::uint32_t>(out.words.size());
      out.words.push_back(base.words[e.word]);
    }
    e.word = renumber[e.word];
  }
  return out;
}

}  // namespace

namespace {

struct PhoneSegment {
  Phoneme phoneme = Phoneme::Silence;  // pauses, fillers and unknown labels: Silence
  int first_frame = 0;
  int last_frame = 0;  // inclusive
};

// The allphone decode of `pcm` as one utterance (batch cepstral mean): the live recognizer's
// settings (pocketsphinx_recognizer.cpp) but the language weight, with the whole input's mean,
// as alignment has it.
std::vector<PhoneSegment> decode_phones(const std::vector<std::int16_t>& pcm, const PocketsphinxModel& model,
                                        double language_weight, double* score_per_frame) {
  char lw[32];
  std::snprintf(lw, sizeof lw, "%g", language_weight);
  PocketsphinxDecoder decoder(
      model, DecoderSearch::Allphone,
      {{"-allphone_ci", "yes"}, {"-lw", lw}, {"-beam", "1e-20"}, {"-pbeam", "1e-20"}});
  ps_decoder_t* ps = decoder.get();
  if (ps_start_utt(ps) < 0) throw RecognizerError("phone recognizer: could not start the search");
  ps_process_raw(ps, pcm.data(), pcm.size(), FALSE, TRUE);
  ps_end_utt(ps);
  std::vector<PhoneSegment> out;
  double acoustic = 0.0;
  for (ps_seg_t* s = ps_seg_iter(ps); s != nullptr; s = ps_seg_next(s)) {
    PhoneSegment seg;
    ps_seg_frames(s, &seg.first_frame, &seg.last_frame);
    std::int32_t ascr = 0, lscr = 0, lback = 0;
    ps_seg_prob(s, &ascr, &lscr, &lback);
    acoustic += ascr;
    const char* w = ps_seg_word(s);
    if (w != nullptr && w[0] != '+')
      if (auto sp = from_arpabet(w); sp && sp->count == 1) seg.phoneme = sp->items[0].phoneme;
    out.push_back(seg);
  }
  if (score_per_frame != nullptr) {
    // Search scores count units of the log base shifted up by SENSCR_SHIFT (10 bits), as in
    // phone_alignment.cpp.
    const int frames = ps_get_n_frames(ps);
    *score_per_frame =
        frames > 0 ? logmath_log_to_ln(ps_get_logmath(ps), 1) * 1024.0 * acoustic / frames : 0.0;
  }
  return out;
}

// Appends [start, end) of phoneme p (merging consecutive pauses).
void append(AlignedSpeech& s, Phoneme p, double start, double end) {
  if (!(end > start)) return;
  if (!s.phonemes.empty() && p == Phoneme::Silence && s.phonemes.back().phoneme == Phoneme::Silence &&
      s.phonemes.back().end.seconds == start) {
    s.phonemes.back().end = MediaTime{end};
    return;
  }
  PhonemeEvent e;
  e.phoneme = p;
  e.start = MediaTime{start};
  e.end = MediaTime{end};
  e.stress_known = false;  // allphone knows no lexical stress
  s.phonemes.push_back(e);
}

}  // namespace

AlignedSpeech recognize_phones_offline(const AudioClip& clip, const PocketsphinxModel& model,
                                       double language_weight, double* score_per_frame) {
  const double duration = clip.duration_seconds();
  AlignedSpeech out;
  out.notation = "arpabet";
  out.duration = MediaTime{duration};
  double t = 0.0;
  for (const PhoneSegment& seg : decode_phones(decoder_pcm(clip), model, language_weight, score_per_frame)) {
    const double end = std::min(frame_boundary_seconds(seg.last_frame + 1), duration);
    if (!(end > t)) continue;
    append(out, seg.phoneme, t, end);
    t = end;
  }
  append(out, Phoneme::Silence, t, duration);
  return out;
}

SpeechFromAudio speech_from_audio(const AudioClip& clip, const AudioOnlyConfig& config,
                                  const ProgressCallback& progress) {
  SpeechFromAudio out;
  const double duration = clip.duration_seconds();
  auto stage = [&](std::string_view name, double fraction) {
    if (progress) progress(name, fraction);
  };
  if (config.source == AudioOnlySource::Phones) {
    stage("recognizing phones", -1.0);
    out.speech = recognize_phones_offline(clip, config.words.model, config.phone_language_weight);
    return out;
  }
  stage("loading the speech models", -1.0);
  WordRecognizer recognizer(config.words);
  out.words = recognizer.recognize(clip, progress);

  std::vector<RecognizedWord> kept;
  for (const auto& w : out.words)
    if (!w.phones.empty()) kept.push_back(w);
  const AudioLevels levels(clip);
  if (kept.empty()) {
    // Nothing recognized: the phones if the audio sounds at all, else silence throughout.
    if (config.fill_gaps && levels.sounding_seconds(0.0, duration) >= config.min_gap_sound_seconds) {
      stage("recognizing phones", -1.0);
      out.speech = recognize_phones_offline(clip, config.words.model, config.phone_language_weight);
      out.filled_gaps = 1;
    } else {
      out.speech.notation = "arpabet";
      out.speech.duration = MediaTime{duration};
      PhonemeEvent pause;
      pause.end = MediaTime{duration};
      out.speech.phonemes.push_back(pause);
    }
    return out;
  }
  const std::vector<AlignmentWord> words = alignment_words(kept, config.espeak_stress);
  try {
    out.speech = align_phonemes(clip, words, config.alignment, progress);
    out.aligned = true;
  } catch (const RecognizerError&) {
    out.speech = segment_evenly(kept, words, duration);
  }
  if (!config.espeak_stress)
    for (PhonemeEvent& e : out.speech.phonemes) e.stress_known = false;

  // Step 4: the spans the phones should fill, in time order (adjacent ones merged).
  std::vector<Span> spans;
  auto add_span = [&](double start, double end) {
    if (!spans.empty() && spans.back().end >= start)
      spans.back().end = std::max(spans.back().end, end);
    else
      spans.push_back({start, end});
  };
  for (const PhonemeEvent& e : out.speech.phonemes) {
    const bool pause = e.phoneme == Phoneme::Silence || e.phoneme == Phoneme::Breath;
    if (pause) {
      if (config.fill_gaps && e.end.seconds - e.start.seconds >= config.min_gap_seconds &&
          levels.sounding_seconds(e.start.seconds, e.end.seconds) >= config.min_gap_sound_seconds) {
        add_span(e.start.seconds, e.end.seconds);
        ++out.filled_gaps;
      }
    } else if (e.word < kept.size() && kept[e.word].posterior < config.min_posterior) {
      add_span(e.start.seconds, e.end.seconds);
      if (e.word_first) ++out.fallback_words;
    }
  }
  if (spans.empty()) return out;
  stage("recognizing phones", -1.0);
  out.speech = splice(out.speech, spans,
                      recognize_phones_offline(clip, config.words.model, config.phone_language_weight));
  return out;
}

AudioOnlyConfig parse_audio_only_settings(std::string_view settings, AudioOnlyConfig c) {
  auto fail = [](std::string_view what) {
    throw std::invalid_argument("recognizer settings: " + std::string(what) +
                                " (keys: source, vocabulary, lw, beam, word-beam, phone-beam, max-hmms, "
                                "flat-pass, lattice, min-posterior, fill-gaps, phone-lw)");
  };
  auto number = [&](std::string_view key, const std::string& v) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size() || !(x >= 0.0)) fail(std::string(key) + "=" + v + ": not a number >= 0");
    return x;
  };
  auto yes_no = [&](std::string_view key, const std::string& v) {
    if (v != "yes" && v != "no") fail(std::string(key) + "=" + v + ": yes or no");
    return v == "yes";
  };
  std::size_t pos = 0;
  while (pos <= settings.size()) {
    std::size_t comma = settings.find(',', pos);
    if (comma == std::string_view::npos) comma = settings.size();
    const std::string_view item = settings.substr(pos, comma - pos);
    pos = comma + 1;
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos) fail("'" + std::string(item) + "' is not key=value");
    const std::string_view key = item.substr(0, eq);
    const std::string v(item.substr(eq + 1));
    if (key == "source") {
      if (v != "words" && v != "phones") fail("source=" + v + ": words or phones");
      c.source = v == "words" ? AudioOnlySource::Words : AudioOnlySource::Phones;
    } else if (key == "vocabulary") {
      c.words.vocabulary = static_cast<std::size_t>(number(key, v));
    } else if (key == "lw") {
      c.words.language_weight = number(key, v);
    } else if (key == "beam") {
      c.words.beam = number(key, v);
    } else if (key == "word-beam") {
      c.words.word_beam = number(key, v);
    } else if (key == "phone-beam") {
      c.words.phone_beam = number(key, v);
    } else if (key == "max-hmms") {
      c.words.max_hmms_per_frame = static_cast<int>(number(key, v));
    } else if (key == "flat-pass") {
      c.words.flat_pass = yes_no(key, v);
    } else if (key == "lattice") {
      c.words.lattice_pass = yes_no(key, v);
    } else if (key == "min-posterior") {
      c.min_posterior = number(key, v);
    } else if (key == "fill-gaps") {
      c.fill_gaps = yes_no(key, v);
    } else if (key == "phone-lw") {
      c.phone_language_weight = number(key, v);
    } else {
      fail("unknown key '" + std::string(key) + "'");
    }
  }
  return c;
}

}  // namespace jali::speech
