#include "net/ingest.h"

#include <cmath>

#include "coarticulation/notation.h"
#include "coarticulation/stated_stress.h"
#include "net/osc_reader.h"

namespace jali::net {
namespace {

constexpr std::size_t kMaxLabel = 16;  // longer labels are not phonemes of any notation we read
constexpr double kMaxTime = 1e7;       // seconds (~115 days): beyond that a time is garbage
constexpr float kMaxLatencyMs = 2000.0f;

bool time_type(char t) { return t == 'f' || t == 'd'; }
bool int_type(char t) { return t == 'i' || t == 'h'; }

class Decoder final : public OscHandler {
 public:
  Decoder(IngestSink& sink, IngestCounters& c) : sink_(sink), c_(c) {}

  void on_message(const OscMessage& m, TimeTag) noexcept override {
    const std::string_view a = m.address();
    if (a == "/jali/phoneme") return phoneme(m, false);
    if (a == "/jali/phoneme/apple") return phoneme(m, true);
    if (a == "/jali/control/ja") return override_control(m, ControlKind::JawOverride);
    if (a == "/jali/control/li") return override_control(m, ControlKind::LipOverride);
    if (a == "/jali/control/latency") return latency(m);
    if (a == "/jali/control/mute") return mute(m);
    c_.unknown_address.fetch_add(1, std::memory_order_relaxed);
  }

 private:
  void bad_args() { c_.bad_arguments.fetch_add(1, std::memory_order_relaxed); }
  void bad_value() { c_.bad_values.fetch_add(1, std::memory_order_relaxed); }

  static bool stream_id(const OscArgument& a, std::uint32_t& out) {
    const std::int64_t v = a.as_int();
    if (v < 0 || v > 0xFFFFFFFFll) return false;
    out = static_cast<std::uint32_t>(v);
    return true;
  }

  void phoneme(const OscMessage& m, bool apple) {
    const std::string_view t = m.types();
    if (t.size() < 4 || t.size() > 7 || !int_type(t[0]) || t[1] != 's' || !time_type(t[2]) ||
        !time_type(t[3])) {
      return bad_args();
    }
    for (std::size_t k = 4; k < t.size(); ++k)
      if (!int_type(t[k])) return bad_args();
    auto r = m.reader();
    IngestPhoneme p;
    const OscArgument stream = r.next();
    const std::string_view label = r.next().s;
    const double start = r.next().as_double();
    const double end = r.next().as_double();
    if (!stream_id(stream, p.stream) || label.empty() || label.size() > kMaxLabel || !std::isfinite(start) ||
        !std::isfinite(end) || start < 0.0 || end < start || end > kMaxTime)
      return bad_value();

    PhonemeEvent& e = p.event;
    e.start = MediaTime{start};
    e.end = MediaTime{end};
    const LabelNotation notation = apple ? LabelNotation::Apple : LabelNotation::Arpabet;
    PhonemeSpelling spelling;
    if (apple) {
      const auto ph = from_apple(label);
      if (!ph) return bad_value();
      spelling.items[0] = {*ph, Stress::None};
      spelling.count = 1;
    } else {
      const auto sp = from_arpabet(label);
      // A label that spells two phonemes cannot be one event with one start and end.
      if (!sp || sp->count != 1) return bad_value();
      spelling = *sp;
    }
    const std::int64_t stress = r.done() ? -1 : r.next().as_int();
    if (stress < -1 || stress > 2) return bad_value();
    // A stated stress follows the rule JSON lines follow (coarticulation/stated_stress.h): AH
    // with 1 is the strut UX; a contradiction of the label's digit or stress on a consonant
    // is refused.
    if (stress >= 0 &&
        apply_stated_stress(notation, label, static_cast<Stress>(stress), spelling) != StatedStress::Applied)
      return bad_value();
    if (spelling.count != 1) return bad_value();
    e.phoneme = spelling.items[0].phoneme;
    e.stress = spelling.items[0].stress;
    if (!r.done()) {
      const std::int64_t word = r.next().as_int();
      if (word < -1 || word >= static_cast<std::int64_t>(PhonemeEvent::kNoWord)) return bad_value();
      e.word = word < 0 ? PhonemeEvent::kNoWord : static_cast<std::uint32_t>(word);
    }
    if (!r.done()) {
      const std::int64_t flags = r.next().as_int();
      if (flags < 0 || flags > 7) return bad_value();
      e.word_first = (flags & 1) != 0;
      e.word_last = (flags & 2) != 0;
      e.destressed_word = (flags & 4) != 0;
    }
    c_.phonemes.fetch_add(1, std::memory_order_relaxed);
    sink_.on_phoneme(p);
  }

  bool stream_and_value(const OscMessage& m, IngestControl& c, double& value) {
    const std::string_view t = m.types();
    if (t.size() != 2 || !int_type(t[0]) || !(t[1] == 'f' || t[1] == 'd')) {
      bad_args();
      return false;
    }
    auto r = m.reader();
    if (!stream_id(r.next(), c.stream)) {
      bad_value();
      return false;
    }
    value = r.next().as_double();
    if (!std::isfinite(value)) {
      bad_value();
      return false;
    }
    return true;
  }

  void deliver(const IngestControl& c) {
    c_.controls.fetch_add(1, std::memory_order_relaxed);
    sink_.on_control(c);
  }

  void override_control(const OscMessage& m, ControlKind kind) {
    IngestControl c;
    c.kind = kind;
    double v = 0.0;
    if (!stream_and_value(m, c, v)) return;
    if (v > 1.0) return bad_value();
    c.release = v < 0.0;
    c.value = c.release ? 0.0f : static_cast<float>(v);
    deliver(c);
  }

  void latency(const OscMessage& m) {
    IngestControl c;
    c.kind = ControlKind::LatencyMs;
    double v = 0.0;
    if (!stream_and_value(m, c, v)) return;
    if (v < 0.0 || v > kMaxLatencyMs) return bad_value();
    c.value = static_cast<float>(v);
    deliver(c);
  }

  void mute(const OscMessage& m) {
    const std::string_view t = m.types();
    if (t.size() != 2 || !int_type(t[0]) || !(int_type(t[1]) || t[1] == 'T' || t[1] == 'F'))
      return bad_args();
    IngestControl c;
    c.kind = ControlKind::Mute;
    auto r = m.reader();
    if (!stream_id(r.next(), c.stream)) return bad_value();
    const OscArgument v = r.next();
    std::int64_t on = v.type == 'T' ? 1 : v.type == 'F' ? 0 : v.as_int();
    if (on != 0 && on != 1) return bad_value();
    c.value = static_cast<float>(on);
    deliver(c);
  }

  IngestSink& sink_;
  IngestCounters& c_;
};

}  // namespace

void decode_ingest(std::span<const std::byte> packet, IngestSink& sink, IngestCounters& counters) noexcept {
  counters.packets.fetch_add(1, std::memory_order_relaxed);
  Decoder d(sink, counters);
  if (decode_osc(packet, d) != OscError::None) counters.malformed.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace jali::net
