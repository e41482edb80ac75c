#include "runtime/formats/json_exporter.h"

#include <nlohmann/json.hpp>

#include "coarticulation/notation.h"
#include "runtime/pipeline/offline_render.h"

namespace jali {

std::string render_to_json(const RenderResult& r, bool with_frames) {
  using nlohmann::json;
  json doc;
  doc["format"] = "jali-rt render";
  doc["version"] = 1;
  doc["fps"] = r.fps;
  doc["duration"] = r.duration;
  doc["visemes"] = json::array();
  for (auto name : kVisemeNames) doc["visemes"].push_back(std::string(name));

  json arts = json::array();
  for (const Articulation& a : r.articulations) {
    arts.push_back({{"viseme", std::string(viseme_name(a.viseme))},
                    {"phoneme", std::string(apple_symbol(a.phoneme))},
                    {"power", a.power},
                    {"start", a.start.seconds},
                    {"end", a.end.seconds},
                    {"onset", a.onset},
                    {"offset", a.offset}});
  }
  doc["articulations"] = std::move(arts);

  json curves = json::object();
  for (const KeyedChannel& ch : r.channels) {
    json keys = json::array();
    for (const ChannelKey& k : ch.keys) keys.push_back({k.t, k.value, k.slope_in, k.slope_out});
    curves[ch.name] = std::move(keys);
  }
  doc["curves"] = std::move(curves);

  if (with_frames) {
    json t = json::array(), ja = json::array(), li = json::array(), jaw = json::array(),
         vis = json::array();
    for (const Frame& f : r.frames) {
      t.push_back(f.t.seconds);
      ja.push_back(f.ja);
      li.push_back(f.li);
      jaw.push_back(f.jaw);
      vis.push_back(f.visemes);
    }
    doc["frames"] = {{"t", t}, {"ja", ja}, {"li", li}, {"jaw", jaw}, {"visemes", vis}};
  }

  doc["summary"] = {{"phonemes", r.phoneme_count},
                    {"words", r.word_count},
                    {"speech_seconds", r.speech_seconds},
                    {"articulations", r.articulations.size()},
                    {"viseme_keys", r.viseme_key_count},
                    {"keys_per_speech_second", r.keys_per_speech_second()},
                    {"jali_source", r.jali_source},
                    {"hf_band_hz", r.hf_band_hz ? json(*r.hf_band_hz) : json(nullptr)},
                    {"frames", r.frames.size()}};
  return doc.dump(1) + "\n";
}

}  // namespace jali
