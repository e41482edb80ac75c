#include "runtime/speech/cloud_tts_relay.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "coarticulation/function_words.h"
#include "coarticulation/vocabulary/phoneme_classes.h"
#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/phoneme_timeline.h"
#include "runtime/speech/cloud_tts_viseme_tables.h"

namespace jali {

namespace {

using nlohmann::json;

struct VisemeEvent {
  double time = 0;  // seconds
  Phoneme phoneme = Phoneme::Silence;
  long line = 0;
};
struct WordMark {
  double time = 0;
  std::string text;
};

const json* member(const json& j, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    const auto it = j.find(n);
    if (it != j.end()) return &*it;
  }
  return nullptr;
}

double number_at(const json* v, const std::string& origin, long line, const char* what) {
  if (v == nullptr || !v->is_number())
    throw InputError::at(origin, line, std::string("expected a number for \"") + what + "\"");
  const double d = v->get<double>();
  if (!std::isfinite(d) || d < 0)
    throw InputError::at(origin, line, std::string("\"") + what + "\" must be a finite number >= 0");
  return d;
}

}  // namespace

std::optional<CloudTtsFormat> parse_cloud_tts_format(std::string_view name) {
  std::string n(name);
  for (char& c : n)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (n == "azure") return CloudTtsFormat::Azure;
  if (n == "polly") return CloudTtsFormat::Polly;
  return std::nullopt;
}

CloudRelayResult relay_cloud_visemes(std::string_view text, CloudTtsFormat format,
                                     const std::string& origin, const CloudRelayOptions& options) {
  std::vector<VisemeEvent> events;
  std::vector<WordMark> words;
  long line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line_no == 1 && line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);  // UTF-8 BOM
    if (line.empty()) continue;
    json j;
    try {
      j = json::parse(line);
    } catch (const json::parse_error& e) {
      throw InputError::at(origin, line_no, std::string("expected one JSON object per line (") + e.what() + ")");
    }
    if (!j.is_object()) throw InputError::at(origin, line_no, "expected a JSON object");

    if (format == CloudTtsFormat::Azure) {
      const double ticks = number_at(member(j, {"AudioOffset", "audioOffset"}), origin, line_no, "AudioOffset");
      const json* id_v = member(j, {"VisemeId", "visemeId"});
      if (id_v == nullptr || !id_v->is_number_integer())
        throw InputError::at(origin, line_no, "expected an integer \"VisemeId\"");
      const auto id = id_v->get<long long>();
      if (id < 0 || id >= static_cast<long long>(cloud_tts::kAzureVisemes.size()))
        throw InputError::at(origin, line_no,
                             "VisemeId " + std::to_string(id) + " is not an Azure viseme id (0..21)");
      events.push_back({ticks * 1e-7, cloud_tts::kAzureVisemes[static_cast<std::size_t>(id)].phoneme, line_no});
      continue;
    }

    const json* type_v = member(j, {"type"});
    if (type_v == nullptr || !type_v->is_string())
      throw InputError::at(origin, line_no, "expected a string \"type\" (viseme, word, sentence, ssml)");
    const std::string type = type_v->get<std::string>();
    const double ms = number_at(member(j, {"time"}), origin, line_no, "time");
    const json* value_v = member(j, {"value"});
    if (value_v == nullptr || !value_v->is_string())
      throw InputError::at(origin, line_no, "expected a string \"value\"");
    const std::string value = value_v->get<std::string>();
    if (type == "viseme") {
      const cloud_tts::PollyVisemeRow* row = nullptr;
      for (const auto& r : cloud_tts::kPollyVisemes)
        if (r.value == value) row = &r;
      if (row == nullptr)
        throw InputError::at(origin, line_no,
                             "\"" + value + "\" is not an en-US Polly viseme (sil p t S T f k i r s u l @ a e E o O)");
      events.push_back({ms * 1e-3, row->phoneme, line_no});
    } else if (type == "word") {
      words.push_back({ms * 1e-3, value});
    } else if (type != "sentence" && type != "ssml") {
      throw InputError::at(origin, line_no, "unknown speech mark type \"" + type + "\" (viseme, word, sentence, ssml)");
    }
  }

  CloudRelayResult out;
  out.speech.notation = format == CloudTtsFormat::Azure ? "azure-viseme" : "polly-viseme";
  out.events = events.size();
  for (std::size_t i = 1; i < events.size(); ++i)
    if (events[i].time < events[i - 1].time)
      throw InputError::at(origin, events[i].line, "event time goes back (events must be in time order)");
  for (std::size_t i = 1; i < words.size(); ++i)
    if (words[i].time < words[i - 1].time)
      throw InputError::at(origin, 0, "word marks go back in time");

  const double last = events.empty() ? 0.0 : events.back().time;
  double end = last + (events.empty() ? 0.0 : kLastEventSeconds);
  if (options.duration) {
    if (*options.duration + kBoundaryTolerance < last)
      throw InputError::at(origin, events.back().line,
                           "the last event is after the end of the audio (" + std::to_string(*options.duration) + " s)");
    end = std::max(*options.duration, last);
  }
  out.speech.duration = MediaTime{end};

  // Word of each event: the last word mark at or before it (pauses belong to no word).
  std::vector<WordInterval>& wi = out.speech.words;
  std::vector<std::uint32_t> word_of_mark(words.size(), PhonemeEvent::kNoWord);
  PhonemeTimeline timeline(MediaTime{0.0});
  std::size_t w = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const double t0 = events[i].time;
    const double t1 = i + 1 < events.size() ? events[i + 1].time : end;
    if (t1 - t0 <= kBoundaryTolerance) {
      ++out.same_time;
      continue;
    }
    const Phoneme p = events[i].phoneme;
    if (is(p, kPause)) {
      timeline.add_pause(p, MediaTime{t0}, MediaTime{t1});
      continue;
    }
    while (w + 1 < words.size() && words[w + 1].time <= t0 + kBoundaryTolerance) ++w;
    std::uint32_t word = PhonemeEvent::kNoWord;
    if (!words.empty() && words[w].time <= t0 + kBoundaryTolerance) {
      if (word_of_mark[w] == PhonemeEvent::kNoWord) {
        word_of_mark[w] = static_cast<std::uint32_t>(wi.size());
        WordInterval iv;
        iv.text = words[w].text;
        iv.start = MediaTime{t0};
        iv.destressed = is_function_word(word_key(iv.text));
        wi.push_back(std::move(iv));
      }
      word = word_of_mark[w];
      wi[word].end = MediaTime{t1};
    }
    PhonemeSpelling s;
    s.items[0] = {p, Stress::None};
    s.count = 1;
    timeline.add_spelling(s, MediaTime{t0}, MediaTime{t1}, word);
  }
  timeline.fill_to(out.speech.duration);
  out.speech.phonemes = std::move(timeline).finish(wi);

  // Stress: the longest vowel of each content word.
  std::vector<std::size_t> longest(wi.size(), out.speech.phonemes.size());
  for (std::size_t i = 0; i < out.speech.phonemes.size(); ++i) {
    const PhonemeEvent& e = out.speech.phonemes[i];
    if (e.word == PhonemeEvent::kNoWord || !is(e.phoneme, kVowel) || wi[e.word].destressed) continue;
    std::size_t& best = longest[e.word];
    if (best == out.speech.phonemes.size() ||
        e.end - e.start > out.speech.phonemes[best].end - out.speech.phonemes[best].start)
      best = i;
  }
  for (std::size_t b : longest)
    if (b < out.speech.phonemes.size()) out.speech.phonemes[b].stress = Stress::Primary;
  return out;
}

CloudRelayResult read_cloud_visemes(const std::string& path, CloudTtsFormat format,
                                    const CloudRelayOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::at(path, 0, "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return relay_cloud_visemes(ss.str(), format, path, options);
}

}  // namespace jali
