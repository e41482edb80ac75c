#include "runtime/speech/pocketsphinx_recognizer.h"

#include <pocketsphinx.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "analysis/resampler.h"
#include "coarticulation/notation.h"

namespace jali::speech {

namespace {

struct Segment {
  std::string label;
  int sf = 0;     // first frame (utterance frames)
  int ef = 0;     // last frame, inclusive
  int since = 0;  // decoded frame count when this exact segment (label, sf, ef) first appeared
  bool same(const Segment& o) const { return sf == o.sf && ef == o.ef && label == o.label; }
};

// The decoder's current best path (partial during an utterance, final after ps_end_utt), in
// frames of the current utterance.
//
// ps_seg_frames adds a stream offset to the search's utterance frames: the front end's estimate
// of where speech began in the stream (its voice-activity start, less -vad_prespeech frames),
// which stays 0 in a stream's first utterance but is about the stream position in every later
// one, and is only known some frames into the utterance. The search itself starts every
// utterance at frame 0 and its backtrace always reaches back to it, so the first segment of a
// path starts at frame 0 plus that offset: subtracting it gives utterance frames whatever the
// offset is at the moment of reading.
void read_segments(ps_decoder_t* ps, std::vector<Segment>& out) {
  out.clear();
  for (ps_seg_t* s = ps_seg_iter(ps); s != nullptr; s = ps_seg_next(s)) {
    Segment seg;
    const char* w = ps_seg_word(s);
    seg.label = w != nullptr ? w : "";
    ps_seg_frames(s, &seg.sf, &seg.ef);
    out.push_back(std::move(seg));
  }
  if (out.empty()) return;
  const int stream_offset = out.front().sf;
  for (Segment& seg : out) {
    seg.sf -= stream_offset;
    seg.ef -= stream_offset;
  }
}

}  // namespace

// Phone-recognition settings of the CMUSphinx tutorial "Phoneme Recognition (caveat emptor)"
// (cmusphinx.github.io/wiki/phonemerecognition: -allphone ... -backtrace yes -beam 1e-20
// -pbeam 1e-20), with context-independent phone HMMs (-allphone_ci yes), about 1/40 of the CPU
// time of context-dependent ones. Language weight 1.0 instead of the tutorial's 2.0: a weaker
// phone language model lets the path follow the sound sooner, which is what a face streamed at a
// short look-ahead shows (mouth classes at phone midpoints, docs/recognition.md "Recognizer
// settings": better at 60 and 90 ms on the dev corpus and on two held-out sets). Live cepstral
// mean: the stream has no end to average over.
std::vector<std::pair<std::string, std::string>> allphone_options() {
  return {{"-allphone_ci", "yes"}, {"-lw", "1.0"}, {"-beam", "1e-20"}, {"-pbeam", "1e-20"}, {"-cmn", "live"}};
}

struct PhoneRecognizer::Impl {
  explicit Impl(const RecognizerConfig& c)
      : config(c),
        decoder(c.model, DecoderSearch::Allphone, allphone_options()),
        resampler(c.sample_rate, PocketsphinxDecoder::kSampleRate) {
    if (!(c.stability_seconds >= 0.0 && c.stability_seconds <= 5.0))
      throw std::invalid_argument("recognizer: stability_seconds must be 0..5");
    if (!(c.max_utterance_seconds >= 1.0 && c.max_utterance_seconds <= 3600.0))
      throw std::invalid_argument("recognizer: max_utterance_seconds must be 1..3600");
    stability_frames = static_cast<int>(std::lround(c.stability_seconds * PocketsphinxDecoder::kFrameRate));
    max_utterance_frames =
        static_cast<int>(std::lround(c.max_utterance_seconds * PocketsphinxDecoder::kFrameRate));
    start_utterance();
  }

  void start_utterance() {
    if (ps_start_utt(decoder.get()) < 0) throw RecognizerError("speech recognizer: could not start the search");
    ++counters.utterances;
    utt_start16 = fed16;
    committed_frame = 0;
    queried_frames = -1;
    segments.clear();
    previous.clear();
  }

  double input_seconds() const { return static_cast<double>(input_samples) / config.sample_rate; }

  void feed(std::span<const float> samples16k) {
    if (samples16k.empty()) return;
    pcm.resize(samples16k.size());
    for (std::size_t i = 0; i < samples16k.size(); ++i) {
      const float v = std::clamp(samples16k[i], -1.0f, 1.0f) * 32767.0f;
      pcm[i] = static_cast<int16>(std::lround(v));
    }
    ps_process_raw(decoder.get(), pcm.data(), pcm.size(), FALSE, FALSE);
    fed16 += samples16k.size();
  }

  // Our phoneme for a segment's label: fillers (+NSN+ ...) and unknown labels are pauses.
  static Phoneme phoneme_of(const Segment& seg, bool* filler, bool* unknown) {
    if (!seg.label.empty() && seg.label.front() == '+') {
      *filler = true;
      return Phoneme::Silence;
    }
    if (auto sp = from_arpabet(seg.label); sp && sp->count == 1) return sp->items[0].phoneme;
    *unknown = true;
    return Phoneme::Silence;
  }

  void emit(const Segment& seg, double end) {
    const double start = last_end;
    if (seg.sf < committed_frame) ++counters.clipped_segments;
    if (!(end > start + 1e-9)) return;  // nothing left of it after clipping
    PhonemeEvent e;
    e.stress_known = false;  // allphone knows no lexical stress
    bool filler = false, unknown = false;
    e.phoneme = phoneme_of(seg, &filler, &unknown);
    counters.filler_segments += filler;
    counters.unknown_segments += unknown;
    e.start = MediaTime{start};
    e.end = MediaTime{end};
    queue.push_back(TimedPhonemeEvent{e, MediaTime{input_seconds()}});
    ++counters.events;
    last_end = end;
  }

  double boundary_time(int utterance_frame) const {
    return static_cast<double>(utt_start16) / PocketsphinxDecoder::kSampleRate +
           frame_boundary_seconds(utterance_frame);
  }

  // Emits the segments that are stable (all of them when `final`, the last one ending at
  // `final_end`).
  void harvest(bool final, double final_end) {
    const int n_frames = ps_get_n_frames(decoder.get());
    if (!final && n_frames == queried_frames) return;
    queried_frames = n_frames;
    previous.swap(segments);
    read_segments(decoder.get(), segments);
    // Carry each segment's first-seen time over from the previous hypothesis when it is there
    // unchanged (both lists are in time order).
    std::size_t j = 0;
    for (Segment& seg : segments) {
      while (j < previous.size() && previous[j].sf < seg.sf) ++j;
      seg.since = (j < previous.size() && previous[j].same(seg)) ? previous[j].since : n_frames;
    }
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const Segment& seg = segments[i];
      const int end_frame = seg.ef + 1;
      if (end_frame <= committed_frame) continue;
      // Stable: the segment (label, start and end) has stayed the same in every hypothesis
      // over the last stability_frames decoded frames. The growing last segment never is.
      if (!final && (i + 1 == segments.size() || n_frames - seg.since < stability_frames)) break;
      const bool last = final && i + 1 == segments.size();
      emit(seg, last ? std::max(final_end, last_end) : std::min(boundary_time(end_frame), final_end));
      committed_frame = end_frame;
    }
  }

  // The unstable tail of the current path, after the last final event, as one tentative set;
  // the last segment is open: it ends at the audio decoded so far.
  void queue_tentative() {
    const double now = static_cast<double>(fed16) / PocketsphinxDecoder::kSampleRate;
    double start = last_end;
    bool first = true;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const Segment& seg = segments[i];
      if (seg.ef + 1 <= committed_frame) continue;
      const bool open = i + 1 == segments.size();
      const double end = open ? now : std::min(boundary_time(seg.ef + 1), now);
      if (!(end > start + 1e-9)) continue;
      PhonemeEvent e;
      e.stress_known = false;
      bool filler = false, unknown = false;
      e.phoneme = phoneme_of(seg, &filler, &unknown);
      e.start = MediaTime{start};
      e.end = MediaTime{end};
      queue.push_back(TimedPhonemeEvent{e, MediaTime{input_seconds()}, true, first});
      first = false;
      start = end;
    }
  }

  void end_utterance(double end_time) {
    ps_end_utt(decoder.get());
    counters.frames += static_cast<std::uint64_t>(std::max(0, ps_get_n_frames(decoder.get())));
    harvest(true, end_time);
    if (last_end < end_time - 1e-9) {
      Segment pause{"SIL", committed_frame, committed_frame};
      emit(pause, end_time);
    }
  }

  void maybe_restart() {
    const int n_frames = ps_get_n_frames(decoder.get());
    if (n_frames < max_utterance_frames) return;
    // In a pause: the path so far ends in ≥ 200 ms of silence, so cutting here loses no phone.
    const bool in_pause = !segments.empty() && segments.back().label == "SIL" &&
                          segments.back().ef - segments.back().sf >= 20;
    if (!in_pause && n_frames < 2 * max_utterance_frames) return;
    end_utterance(static_cast<double>(fed16) / PocketsphinxDecoder::kSampleRate);
    start_utterance();
  }

  RecognizerConfig config;
  PocketsphinxDecoder decoder;
  StreamingResampler resampler;
  RecognizerCounters counters;
  std::vector<float> resampled;
  std::vector<int16> pcm;
  std::vector<Segment> segments;
  std::vector<Segment> previous;
  std::vector<TimedPhonemeEvent> queue;
  int stability_frames = 0;
  int max_utterance_frames = 0;
  std::uint64_t input_samples = 0;  // at config.sample_rate
  std::uint64_t fed16 = 0;          // 16 kHz samples given to the decoder
  std::uint64_t utt_start16 = 0;    // first 16 kHz sample of the current utterance
  int committed_frame = 0;          // utterance frame where the next event starts
  int queried_frames = -1;
  double last_end = 0.0;            // media time where the next event starts
  bool finished = false;
};

PhoneRecognizer::PhoneRecognizer(const RecognizerConfig& config) : impl_(std::make_unique<Impl>(config)) {}

PhoneRecognizer::~PhoneRecognizer() {
  if (impl_ && !impl_->finished) ps_end_utt(impl_->decoder.get());
}

void PhoneRecognizer::process(std::span<const float> audio) {
  Impl& m = *impl_;
  if (m.finished || audio.empty()) return;
  ++m.counters.blocks;
  m.input_samples += audio.size();
  m.resampled.clear();
  m.resampler.process(audio, m.resampled);
  m.counters.nonfinite_samples = m.resampler.nonfinite_samples();
  m.feed(m.resampled);
  m.harvest(false, m.input_seconds());
  m.maybe_restart();
  if (m.config.tentative) m.queue_tentative();
}

void PhoneRecognizer::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.resampled.clear();
  m.resampler.finish(m.resampled);
  m.feed(m.resampled);
  m.end_utterance(m.input_seconds());
  m.finished = true;
}

std::size_t PhoneRecognizer::pop_events(std::vector<TimedPhonemeEvent>& out) {
  Impl& m = *impl_;
  const std::size_t n = m.queue.size();
  out.insert(out.end(), m.queue.begin(), m.queue.end());
  m.queue.clear();
  return n;
}

MediaTime PhoneRecognizer::audio_time() const noexcept { return MediaTime{impl_->input_seconds()}; }

const RecognizerCounters& PhoneRecognizer::counters() const noexcept { return impl_->counters; }

AlignedSpeech recognize_clip(const AudioClip& clip, RecognizerConfig config, std::size_t block_samples,
                             std::vector<TimedPhonemeEvent>* timed) {
  config.sample_rate = clip.sample_rate;
  PhoneRecognizer recognizer(config);
  const std::size_t block = block_samples == 0 ? std::max<std::size_t>(clip.samples.size(), 1) : block_samples;
  std::vector<TimedPhonemeEvent> events;
  const std::span<const float> all(clip.samples);
  for (std::size_t i = 0; i < all.size(); i += block) {
    recognizer.process(all.subspan(i, std::min(block, all.size() - i)));
    recognizer.pop_events(events);
  }
  recognizer.finish();
  recognizer.pop_events(events);
  if (timed != nullptr) timed->insert(timed->end(), events.begin(), events.end());

  AlignedSpeech speech;
  speech.notation = "arpabet";
  speech.duration = MediaTime{clip.duration_seconds()};
  for (const TimedPhonemeEvent& t : events) {
    if (t.tentative) continue;
    if (!speech.phonemes.empty() && t.event.phoneme == Phoneme::Silence &&
        speech.phonemes.back().phoneme == Phoneme::Silence) {
      speech.phonemes.back().end = t.event.end;
      continue;
    }
    speech.phonemes.push_back(t.event);
  }
  return speech;
}

}  // namespace jali::speech
