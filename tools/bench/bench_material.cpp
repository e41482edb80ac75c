#include "tools/bench/bench_material.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "analysis/resampler.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/audio_file.h"
#include "runtime/formats/phoneme_file.h"

namespace jali::bench {

BenchMaterial load_material(const std::string& audio_path, const std::string& phoneme_path, int rate,
                            double seconds) {
  AudioClip one = read_audio_file(audio_path);
  const AlignedSpeech speech = read_phoneme_file(phoneme_path);
  const int source_rate = one.sample_rate;
  one.samples = resample_clip(one.samples, one.sample_rate, rate);
  one.sample_rate = rate;
  const double period = std::max(one.duration_seconds(), speech.duration.seconds);
  const auto period_samples = static_cast<std::size_t>(std::ceil(period * rate));
  one.samples.resize(period_samples, 0.0f);
  const int copies = std::max(1, static_cast<int>(std::ceil(seconds / (static_cast<double>(period_samples) / rate) - 1e-9)));

  BenchMaterial m;
  m.clip = one;
  m.clip.samples.clear();
  m.clip.samples.reserve(period_samples * static_cast<std::size_t>(copies));
  std::uint32_t words = 0;
  for (const auto& p : speech.phonemes)
    if (p.word != PhonemeEvent::kNoWord) words = std::max(words, p.word + 1);
  for (int c = 0; c < copies; ++c) {
    const double offset = static_cast<double>(period_samples) * c / rate;
    m.clip.samples.insert(m.clip.samples.end(), one.samples.begin(), one.samples.end());
    for (PhonemeEvent p : speech.phonemes) {
      p.start = p.start + offset;
      p.end = p.end + offset;
      if (p.word != PhonemeEvent::kNoWord) p.word += words * static_cast<std::uint32_t>(c);
      m.speech.phonemes.push_back(p);
    }
  }
  // Cut to exactly `seconds` (when that is at least one utterance): phonemes past the cut go,
  // the one it splits ends there.
  const auto want = static_cast<std::size_t>(std::llround(seconds * rate));
  if (want >= period_samples && want < m.clip.samples.size()) {
    m.clip.samples.resize(want);
    const double end = static_cast<double>(want) / rate;
    while (!m.speech.phonemes.empty() && m.speech.phonemes.back().start.seconds >= end) m.speech.phonemes.pop_back();
    if (!m.speech.phonemes.empty() && m.speech.phonemes.back().end.seconds > end) m.speech.phonemes.back().end = MediaTime{end};
  }
  m.utterance_samples = period_samples;
  m.speech.duration = MediaTime{static_cast<double>(m.clip.samples.size()) / rate};
  m.speech.notation = speech.notation;
  m.source = std::filesystem::path(audio_path).filename().string() + " (" + std::to_string(source_rate) + " Hz" +
             (source_rate != rate ? ", resampled to " + std::to_string(rate) : std::string()) + ") x" +
             std::to_string(copies);
  return m;
}

PhasedMaterial phase_streams(const BenchMaterial& m, int streams, bool in_step) {
  const std::size_t period = m.utterance_samples;
  const double rate = m.clip.sample_rate;
  if (period == 0 || m.clip.samples.size() < period || streams < 1)
    throw std::invalid_argument("phase_streams: the material is not a whole tiling");
  PhasedMaterial out;
  for (int i = 0; i < streams; ++i) {
    const auto offset = in_step ? 0 : static_cast<std::size_t>(static_cast<double>(period) * i / streams);
    out.offsets.push_back(offset);
    const double shift = static_cast<double>(offset) / rate;
    std::vector<PhonemeEvent> mine;
    for (PhonemeEvent p : m.speech.phonemes) {
      if (p.start.seconds < shift) continue;
      p.start = MediaTime{p.start.seconds - shift};
      p.end = MediaTime{p.end.seconds - shift};
      mine.push_back(p);
    }
    out.phonemes.push_back(std::move(mine));
  }
  return out;
}

std::string corpus_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("JALI_CORPUS"); env != nullptr && fs::is_directory(env)) return env;
  std::error_code ec;
  for (fs::path start : {fs::read_symlink("/proc/self/exe", ec).parent_path(), fs::current_path(ec)}) {
    for (fs::path p = start; !p.empty(); p = p.parent_path()) {
      const fs::path c = p / "tests" / "data" / "corpus";
      if (fs::is_directory(c, ec)) return c.string();
      if (p == p.parent_path()) break;
    }
  }
  throw InputError("cannot find the bundled corpus (tests/data/corpus); set JALI_CORPUS or give --audio/--phonemes");
}

}  // namespace jali::bench
