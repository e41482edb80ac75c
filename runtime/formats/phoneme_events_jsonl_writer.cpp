#include "runtime/formats/phoneme_events_jsonl_writer.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "coarticulation/notation.h"
#include "coarticulation/vocabulary/phoneme_classes.h"

namespace jali {

std::string phoneme_events_to_jsonl(const AlignedSpeech& speech, std::string_view comment) {
  std::string out;
  if (!comment.empty()) out.append("# ").append(comment).append("\n");
  for (const PhonemeEvent& e : speech.phonemes) {
    const bool pause = is(e.phoneme, kPause);
    nlohmann::ordered_json j;
    j["phoneme"] = std::string(pause ? "sil" : apple_symbol(e.phoneme));
    j["notation"] = "apple";
    j["start"] = e.start.seconds;
    j["end"] = e.end.seconds;
    if (!pause) {
      if (is(e.phoneme, kVowel)) j["stress"] = static_cast<int>(e.stress);
      if (e.word != PhonemeEvent::kNoWord) {
        j["word"] = speech.words.at(e.word).text;
        j["word_index"] = e.word;
        j["destressed"] = e.destressed_word;
      }
    }
    out += j.dump() + "\n";
  }
  return out;
}

std::string recognized_events_to_jsonl(std::span<const PhonemeEvent> events,
                                       std::span<const double> available_seconds) {
  if (available_seconds.size() != events.size())
    throw std::invalid_argument("recognized_events_to_jsonl: one available time per event");
  std::string out;
  char line[192];
  for (std::size_t i = 0; i < events.size(); ++i) {
    const PhonemeEvent& e = events[i];
    const std::string label = to_arpabet(StressedPhoneme{e.phoneme, e.stress});
    std::snprintf(line, sizeof line, "{\"phoneme\":\"%s\",\"start\":%.6f,\"end\":%.6f,\"available\":%.6f%s}\n",
                  label.c_str(), e.start.seconds, e.end.seconds, available_seconds[i],
                  e.stress_known ? "" : ",\"stress_known\":false");
    out += line;
  }
  return out;
}

}  // namespace jali
