#include "runtime/speech/word_recognizer.h"

#include <pocketsphinx.h>
#include <sphinxbase/ngram_model.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

namespace jali::speech {

namespace {

std::string number(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", v);
  return s;
}

std::vector<std::pair<std::string, std::string>> search_options(const WordRecognizerConfig& c) {
  return {{"-lw", number(c.language_weight)},
          {"-beam", number(c.beam)},
          {"-wbeam", number(c.word_beam)},
          {"-pbeam", number(c.phone_beam)},
          {"-maxhmmpf", std::to_string(c.max_hmms_per_frame)},
          {"-fwdflat", c.flat_pass ? "yes" : "no"},
          {"-bestpath", c.lattice_pass ? "yes" : "no"}};
}
struct LanguageModel {
  ngram_model_t* lm = nullptr;
  ~LanguageModel() {
    if (lm != nullptr) ngram_model_free(lm);
  }
};

struct WordHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view s) const noexcept { return std::hash<std::string_view>{}(s); }
};
using WordSet = std::unordered_set<std::string, WordHash, std::equal_to<>>;

// The `keep` most probable unigrams of the model (all when keep is 0 or larger than the model).
WordSet most_probable_words(ngram_model_t* lm, std::size_t keep) {
  std::vector<std::pair<std::int32_t, std::int32_t>> scored;  // (log probability, word id)
  const std::int32_t n = static_cast<std::int32_t>(ngram_model_get_counts(lm)[0]);
  scored.reserve(static_cast<std::size_t>(n));
  for (std::int32_t wid = 0; wid < n; ++wid) {
    std::int32_t used = 0;
    scored.emplace_back(ngram_ng_score(lm, wid, nullptr, 0, &used), wid);
  }
  if (keep != 0 && keep < scored.size()) {
    std::nth_element(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(keep), scored.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    scored.resize(keep);
  }
  WordSet words;
  words.reserve(scored.size() * 2);
  for (const auto& [score, wid] : scored) words.emplace(ngram_word(lm, wid));
  return words;
}

// "read(2)" -> "read": the dictionary's mark of an alternative pronunciation.
std::string_view base_word(std::string_view word) {
  const auto paren = word.find('(');
  return paren == std::string_view::npos || paren == 0 ? word : word.substr(0, paren);
}

bool is_filler(std::string_view word) {
  return word.empty() || word.front() == '<' || word.front() == '[' || word.front() == '+';
}

}  // namespace

struct WordRecognizer::Impl {
  explicit Impl(const WordRecognizerConfig& c)
      : config(c), decoder(c.model, DecoderSearch::Words, search_options(c)) {
    if (!(c.max_utterance_seconds >= 1.0))
      throw std::invalid_argument("word recognizer: max_utterance_seconds must be at least 1");
    ps_decoder_t* ps = decoder.get();
    LanguageModel lm;
    lm.lm = ngram_model_read(ps_get_config(ps), c.model.word_lm.c_str(), NGRAM_AUTO, ps_get_logmath(ps));
    if (lm.lm == nullptr)
      throw RecognizerError("speech model: cannot read the word language model " + c.model.word_lm);
    const WordSet wanted = most_probable_words(lm.lm, c.vocabulary);

    std::ifstream in(c.model.dictionary, std::ios::binary);
    std::string all;
    if (in) {
      in.seekg(0, std::ios::end);
      all.resize(static_cast<std::size_t>(std::max<std::streamoff>(in.tellg(), 0)));
      in.seekg(0);
      in.read(all.data(), static_cast<std::streamsize>(all.size()));
    }
    if (!in)
      throw RecognizerError("speech model: cannot read the pronunciation dictionary " + c.model.dictionary);
    std::unordered_set<std::string_view, WordHash, std::equal_to<>> loaded;
    std::string word, phone_string;
    std::size_t pos = 0;
    while (pos < all.size()) {
      std::size_t eol = all.find('\n', pos);
      if (eol == std::string::npos) eol = all.size();
      const std::string_view line(all.data() + pos, eol - pos);
      pos = eol + 1;
      const std::size_t space = line.find_first_of(" \t");
      if (space == std::string_view::npos || space == 0) continue;
      const std::string_view entry = line.substr(0, space);
      const auto found = wanted.find(base_word(entry));
      if (found == wanted.end()) continue;
      std::string_view phones = line.substr(space + 1);
      while (!phones.empty() && std::isspace(static_cast<unsigned char>(phones.back())))
        phones.remove_suffix(1);
      word.assign(entry);
      phone_string.assign(phones);
      if (ps_add_word(ps, word.c_str(), phone_string.c_str(), FALSE) < 0)
        continue;  // a phone the model lacks
      pronunciations.emplace(word, phone_string);
      loaded.insert(*found);
    }
    if (loaded.empty())
      throw RecognizerError("speech model: no word of the language model " + c.model.word_lm +
                            " is in the dictionary " + c.model.dictionary);
    vocabulary = loaded.size();
    if (ps_set_lm(ps, "words", lm.lm) < 0 || ps_set_search(ps, "words") < 0)
      throw RecognizerError("word recognizer: pocketsphinx refused the language model " + c.model.word_lm);
  }

  void decode_piece(const std::int16_t* pcm, std::size_t n, double offset, std::vector<RecognizedWord>& out) {
    ps_decoder_t* ps = decoder.get();
    if (ps_start_utt(ps) < 0) throw RecognizerError("word recognizer: could not start the search");
    // One call with the whole piece: cepstral mean over the piece (batch), as for alignment.
    ps_process_raw(ps, pcm, n, FALSE, TRUE);
    ps_end_utt(ps);
    logmath_t* lmath = ps_get_logmath(ps);
    for (ps_seg_t* s = ps_seg_iter(ps); s != nullptr; s = ps_seg_next(s)) {
      const char* w = ps_seg_word(s);
      if (w == nullptr || is_filler(w)) continue;
      int sf = 0, ef = 0;
      ps_seg_frames(s, &sf, &ef);
      std::int32_t ascr = 0, lscr = 0, lback = 0;
      const std::int32_t prob = ps_seg_prob(s, &ascr, &lscr, &lback);
      RecognizedWord r;
      r.text = std::string(base_word(w));
      if (auto it = pronunciations.find(w); it != pronunciations.end()) {
        std::istringstream phones(it->second);
        for (std::string p; phones >> p;) r.phones.push_back(p);
      }
      r.start = MediaTime{offset + frame_boundary_seconds(sf)};
      r.end = MediaTime{offset + frame_boundary_seconds(ef + 1)};
      r.posterior = config.lattice_pass ? std::clamp(logmath_exp(lmath, prob), 0.0, 1.0) : 1.0;
      out.push_back(std::move(r));
    }
  }

  WordRecognizerConfig config;
  PocketsphinxDecoder decoder;
  std::unordered_map<std::string, std::string> pronunciations;  // dictionary entry -> phones
  std::size_t vocabulary = 0;
};

WordRecognizer::WordRecognizer(const WordRecognizerConfig& config) : impl_(std::make_unique<Impl>(config)) {}

WordRecognizer::~WordRecognizer() = default;

std::size_t WordRecognizer::vocabulary_size() const noexcept { return impl_->vocabulary; }

std::vector<RecognizedWord> WordRecognizer::recognize(const AudioClip& clip,
                                                      const ProgressCallback& progress) {
  std::vector<RecognizedWord> words;
  if (clip.samples.empty() || clip.sample_rate <= 0) return words;
  const std::vector<std::int16_t> pcm = decoder_pcm(clip);
  std::vector<std::size_t> cuts = utterance_cuts(pcm, impl_->config.max_utterance_seconds);
  cuts.push_back(pcm.size());
  constexpr std::string_view kStage = "recognizing words";
  if (progress) progress(kStage, 0.0);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double offset = static_cast<double>(cuts[i]) / PocketsphinxDecoder::kSampleRate;
    impl_->decode_piece(pcm.data() + cuts[i], cuts[i + 1] - cuts[i], offset, words);
    if (progress) progress(kStage, static_cast<double>(cuts[i + 1]) / static_cast<double>(pcm.size()));
  }
  return words;
}

std::vector<std::size_t> utterance_cuts(const std::vector<std::int16_t>& pcm, double max_seconds) {
  constexpr std::size_t kFrame = PocketsphinxDecoder::kSampleRate / 100;  // 10 ms
  constexpr std::size_t kWindowFrames = 30;                               // 300 ms
  const std::size_t max_frames = static_cast<std::size_t>(max_seconds * 100.0);
  const std::size_t n_frames = pcm.size() / kFrame;
  std::vector<double> energy(n_frames);
  for (std::size_t f = 0; f < n_frames; ++f) {
    double e = 0.0;
    for (std::size_t i = f * kFrame; i < (f + 1) * kFrame; ++i) e += static_cast<double>(pcm[i]) * pcm[i];
    energy[f] = e;
  }
  std::vector<std::size_t> cuts = {0};
  std::size_t start = 0;  // frame
  while (n_frames - start > max_frames) {
    // The quietest window in [start + 2/3 max, start + max): its centre is the cut.
    const std::size_t lo = start + max_frames * 2 / 3;
    const std::size_t hi = start + max_frames - kWindowFrames;
    double sum = 0.0;
    for (std::size_t f = lo; f < lo + kWindowFrames; ++f) sum += energy[f];
    double best = sum;
    std::size_t best_at = lo;
    for (std::size_t f = lo + 1; f <= hi; ++f) {
      sum += energy[f + kWindowFrames - 1] - energy[f - 1];
      if (sum < best) {
        best = sum;
        best_at = f;
      }
    }
    start = best_at + kWindowFrames / 2;
    cuts.push_back(start * kFrame);
  }
  return cuts;
}

}  // namespace jali::speech
