#include "runtime/speech/phone_alignment.h"

#include <pocketsphinx.h>
#include <sphinxbase/fsg_model.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace jali::speech {

namespace {

constexpr const char* kSilenceWord = "sil_";

// The model phone a phoneme of ours is aligned as: its CMUdict symbol without the stress digit
// ("AH0" -> "AH"); pauses align as the model's SIL.
std::string model_phone(const StressedPhoneme& p) {
  if (p.phoneme == Phoneme::Silence || p.phoneme == Phoneme::Breath) return "SIL";
  std::string s = to_arpabet(p);
  while (!s.empty() && std::isdigit(static_cast<unsigned char>(s.back()))) s.pop_back();
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string grammar_word(const std::string& phone) {
  if (phone == "SIL") return kSilenceWord;
  std::string w = "ph_";
  for (char c : phone) w.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return w;
}

struct FlatPhone {
  StressedPhoneme phoneme;
  std::size_t word = 0;
  std::string grammar_word;
};

struct AlignedSegment {
  bool pause = false;
  std::size_t phone = 0;  // index into the flat sequence (not a pause)
  int sf = 0;
  int ef = 0;
};

// One decoding attempt with beam `beam`. Returns false when the search did not end on the
// grammar's final state (the segmentation does not spell the whole sequence).
bool decode(const std::vector<std::int16_t>& pcm, const std::vector<FlatPhone>& flat, std::size_t n_words,
            const AlignmentConfig& config, const std::string& beam, std::vector<AlignedSegment>& segments,
            AlignmentQuality& quality) {
  PocketsphinxDecoder decoder(config.model, DecoderSearch::Grammar,
                              {{"-fsgusefiller", "no"},
                               {"-beam", beam},
                               {"-pbeam", beam},
                               {"-wbeam", beam},
                               {"-maxhmmpf", "-1"}});
  ps_decoder_t* ps = decoder.get();
  std::vector<std::string> added;
  auto add_word = [&](const std::string& word, const std::string& phone) {
    if (std::find(added.begin(), added.end(), word) != added.end()) return;
    if (ps_add_word(ps, word.c_str(), phone.c_str(), TRUE) < 0)
      throw RecognizerError("transcript alignment: the acoustic model has no phone '" + phone + "'");
    added.push_back(word);
  };
  add_word(kSilenceWord, "SIL");
  for (const FlatPhone& f : flat) add_word(f.grammar_word, model_phone(f.phoneme));

  // States: 0 -[sil]-> 1, then each phone one transition, and after every word an optional
  // silence (a silence transition and a null transition in parallel).
  const int n_states = static_cast<int>(2 + flat.size() + n_words);
  logmath_t* lmath = ps_get_logmath(ps);
  fsg_model_t* fsg = fsg_model_init("align", lmath, 1.0f, n_states);
  const int sil = fsg_model_word_add(fsg, kSilenceWord);
  int state = 0;
  auto optional_silence = [&] {
    fsg_model_trans_add(fsg, state, state + 1, 0, sil);
    fsg_model_null_trans_add(fsg, state, state + 1, 0);
    ++state;
  };
  optional_silence();
  std::size_t k = 0;
  for (std::size_t w = 0; w < n_words; ++w) {
    for (; k < flat.size() && flat[k].word == w; ++k) {
      const int wid = fsg_model_word_add(fsg, flat[k].grammar_word.c_str());
      fsg_model_trans_add(fsg, state, state + 1, 0, wid);
      ++state;
    }
    optional_silence();
  }
  fsg->start_state = 0;
  fsg->final_state = state;
  glist_free(fsg_model_null_trans_closure(fsg, nullptr));
  const int set = ps_set_fsg(ps, "align", fsg);
  fsg_model_free(fsg);  // the search holds its own reference
  if (set < 0 || ps_set_search(ps, "align") < 0)
    throw RecognizerError("transcript alignment: pocketsphinx refused the phone grammar");

  if (ps_start_utt(ps) < 0) throw RecognizerError("transcript alignment: could not start the search");
  // One call with the whole clip (full_utt): cepstral mean over the whole utterance, as
  // pocketsphinx_batch does.
  ps_process_raw(ps, pcm.data(), pcm.size(), FALSE, TRUE);
  ps_end_utt(ps);

  segments.clear();
  std::size_t next = 0;
  double acoustic = 0.0;
  for (ps_seg_t* s = ps_seg_iter(ps); s != nullptr; s = ps_seg_next(s)) {
    const char* w = ps_seg_word(s);
    if (w == nullptr) continue;
    const std::string word(w);
    AlignedSegment seg;
    ps_seg_frames(s, &seg.sf, &seg.ef);
    std::int32_t ascr = 0, lscr = 0, lback = 0;
    ps_seg_prob(s, &ascr, &lscr, &lback);
    acoustic += ascr;
    if (word == "(NULL)") continue;
    if (word == kSilenceWord || word == "<sil>" || word == "<s>" || word == "</s>") {
      seg.pause = true;
    } else {
      if (next >= flat.size() || flat[next].grammar_word != word) return false;
      seg.phone = next++;
    }
    segments.push_back(seg);
  }
  quality.beam = beam;
  quality.frames = ps_get_n_frames(ps);
  // Search scores count units of the decoder's log base shifted up by SENSCR_SHIFT (10 bits);
  // logmath_log_to_ln(lmath, 1) is one unit of the base in natural log.
  constexpr double kSenoneScoreShift = 1 << 10;
  quality.acoustic_score_per_frame =
      quality.frames > 0 ? logmath_log_to_ln(lmath, 1) * kSenoneScoreShift * acoustic / quality.frames : 0.0;
  return next == flat.size();
}

}  // namespace

AlignedSpeech align_phonemes(const AudioClip& clip, std::span<const AlignmentWord> words,
                             const AlignmentConfig& config, const ProgressCallback& progress,
                             AlignmentQuality* quality) {
  std::vector<FlatPhone> flat;
  for (std::size_t w = 0; w < words.size(); ++w)
    for (const StressedPhoneme& p : words[w].phonemes)
      flat.push_back(FlatPhone{p, w, grammar_word(model_phone(p))});
  if (flat.empty()) throw std::invalid_argument("transcript alignment: no phonemes to align");
  if (clip.sample_rate <= 0 || clip.samples.empty())
    throw std::invalid_argument("transcript alignment: no audio to align");
  if (config.beams.empty()) throw std::invalid_argument("transcript alignment: no beam widths");

  const std::vector<std::int16_t> pcm = decoder_pcm(clip);
  std::vector<AlignedSegment> segments;
  AlignmentQuality measured;
  bool ok = false;
  for (const std::string& beam : config.beams) {
    if (progress) progress("aligning", -1.0);
    if ((ok = decode(pcm, flat, words.size(), config, beam, segments, measured))) break;
  }
  if (quality != nullptr) *quality = measured;
  if (!ok)
    throw RecognizerError("transcript alignment: pocketsphinx did not reach the end of the " +
                          std::to_string(flat.size()) +
                          "-phone sequence (does the transcript match the audio?)");

  const double duration = clip.duration_seconds();
  auto boundary = [&](int frame) {
    const double t = config.centre_boundaries ? frame_boundary_seconds(frame)
                                              : static_cast<double>(frame) / PocketsphinxDecoder::kFrameRate;
    return std::min(t, duration);
  };

  AlignedSpeech out;
  out.notation = "arpabet";
  out.duration = MediaTime{duration};
  auto push_pause = [&](double start, double end) {
    if (!(end > start)) return;
    if (!out.phonemes.empty() && out.phonemes.back().phoneme == Phoneme::Silence) {
      out.phonemes.back().end = MediaTime{end};
      return;
    }
    PhonemeEvent e;
    e.phoneme = Phoneme::Silence;
    e.start = MediaTime{start};
    e.end = MediaTime{end};
    out.phonemes.push_back(e);
  };
  double t = 0.0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const AlignedSegment& seg = segments[i];
    double end = boundary(seg.ef + 1);
    if (seg.pause) {
      push_pause(t, end);
      t = std::max(t, end);
      continue;
    }
    const FlatPhone& f = flat[seg.phone];
    // A phone always gets time: at least up to its last frame's boundary, never before t.
    if (!(end > t)) end = t;
    PhonemeEvent e;
    e.phoneme = f.phoneme.phoneme;
    e.stress = f.phoneme.stress;
    e.start = MediaTime{t};
    e.end = MediaTime{end};
    e.word = static_cast<std::uint32_t>(f.word);
    e.word_first = seg.phone == 0 || flat[seg.phone - 1].word != f.word;
    e.word_last = seg.phone + 1 == flat.size() || flat[seg.phone + 1].word != f.word;
    e.destressed_word = words[f.word].destressed;
    out.phonemes.push_back(e);
    t = end;
  }
  push_pause(t, duration);

  // Words: the span of their phonemes; a word without phonemes sits at the end of the previous.
  out.words.resize(words.size());
  double last = 0.0;
  for (std::size_t w = 0; w < words.size(); ++w) {
    out.words[w].text = words[w].text;
    out.words[w].destressed = words[w].destressed;
    out.words[w].start = out.words[w].end = MediaTime{last};
    bool seen = false;
    for (const PhonemeEvent& e : out.phonemes) {
      if (e.word != w) continue;
      if (!seen) out.words[w].start = e.start;
      seen = true;
      out.words[w].end = e.end;
    }
    last = out.words[w].end.seconds;
  }
  return out;
}

AlignedSpeech align_transcript(const AudioClip& clip, std::span<const PlannedWord> words,
                               const AlignmentConfig& config, const ProgressCallback& progress,
                               AlignmentQuality* quality) {
  std::vector<AlignmentWord> aw;
  aw.reserve(words.size());
  for (const PlannedWord& w : words) aw.push_back(AlignmentWord{w.text, w.phonemes, w.destressed});
  return align_phonemes(clip, aw, config, progress, quality);
}

AlignedSpeech align_text(const AudioClip& clip, std::string_view text, const AlignmentConfig& config,
                         const G2POptions& g2p, const ProgressCallback& progress, AlignmentQuality* quality) {
  const std::vector<PlannedWord> words = text_to_phonemes(text, g2p);
  return align_transcript(clip, words, config, progress, quality);
}

std::vector<AlignmentWord> alignment_words(const AlignedSpeech& speech) {
  std::vector<AlignmentWord> out(speech.words.size());
  for (std::size_t w = 0; w < speech.words.size(); ++w) {
    out[w].text = speech.words[w].text;
    out[w].destressed = speech.words[w].destressed;
  }
  for (const PhonemeEvent& e : speech.phonemes) {
    if (e.word == PhonemeEvent::kNoWord || e.word >= out.size()) continue;
    if (e.phoneme == Phoneme::Silence || e.phoneme == Phoneme::Breath) continue;
    out[e.word].phonemes.push_back(StressedPhoneme{e.phoneme, e.stress});
  }
  return out;
}

}  // namespace jali::speech
