#include "runtime/engine/replay_feeder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "runtime/rt/realtime_scope.h"
#include "runtime/rt/thread_name.h"
#include "runtime/rt/thread_priority.h"
#include "runtime/rt/wall_clock.h"

namespace jali::engine {

ReplayFeeder::ReplayFeeder(std::vector<ReplayStream> streams, ReplayConfig config)
    : config_(config), ticks_(config.realtime ? config.tick_trace_capacity : 0) {
  if (config.block_frames == 0) throw std::invalid_argument("replay: block_frames must be > 0");
  if (!(config.max_ahead_seconds > 0.0)) throw std::invalid_argument("replay: max_ahead_seconds must be > 0");
  if (!(config.tick_seconds >= 0.0 && config.tick_seconds < 1.0))
    throw std::invalid_argument("replay: tick_seconds must be in [0, 1)");
  if (!(config.stagger_seconds <= 1.0)) throw std::invalid_argument("replay: stagger_seconds must be at most 1 s");
  const std::size_t n = streams.size();
  for (std::size_t i = 0; i < n; ++i) {
    const ReplayStream& s = streams[i];
    if (s.input == nullptr) throw std::invalid_argument("replay: stream without an input");
    if (!(s.aligner_lag_seconds >= 0.0)) throw std::invalid_argument("replay: aligner lag must be >= 0");
    Cursor c;
    c.stream = s;
    if (!s.release_samples.empty() && s.release_samples.size() != s.phonemes.size())
      throw std::invalid_argument("replay: release_samples must hold one sample per phoneme");
    if (!s.kinds.empty() && s.kinds.size() != s.phonemes.size())
      throw std::invalid_argument("replay: kinds must hold one kind per phoneme");
    const double rate = s.input->sample_rate();
    if (!s.release_samples.empty()) {
      c.release.assign(s.release_samples.begin(), s.release_samples.end());
    } else {
      for (const PhonemeEvent& p : s.phonemes) {
        const double t = std::max(0.0, (p.end.seconds + s.aligner_lag_seconds) * rate);
        c.release.push_back(static_cast<std::uint64_t>(std::llround(t)));
      }
    }
    // An aligner emits in order; keep release points monotone so the FIFO holds exactly.
    for (std::size_t k = 1; k < c.release.size(); ++k) c.release[k] = std::max(c.release[k], c.release[k - 1]);
    if (config.realtime && n > 1) {
      const double span_ns = config.stagger_seconds < 0.0 ? 1e9 * static_cast<double>(config.block_frames) / rate
                                                           : 1e9 * config.stagger_seconds;
      c.offset_ns = static_cast<std::int64_t>(span_ns * static_cast<double>(i) / static_cast<double>(n));
    }
    cursors_.push_back(std::move(c));
  }
  // As fast as possible the feeder sleeps while every stream is far enough ahead; the worker
  // marks a stream once it has consumed all of it, and the feeder refills it in one burst, so the
  // next service takes the whole limit again. (Marked earlier, at half or at the first block,
  // the feeder topped streams up while they were being consumed, and the services shrank: 60-70 %
  // more of them.)
  if (!config.realtime)
    for (auto& c : cursors_) c.stream.input->set_consumption_listener(&drained_, drained_.add_slot(), 0);
}

// Unconsumed audio a stream may have as fast as possible (at least one block).
std::uint64_t ReplayFeeder::ahead_limit(const Cursor& c) const noexcept {
  const auto limit = static_cast<std::uint64_t>(config_.max_ahead_seconds * c.stream.input->sample_rate());
  return std::max<std::uint64_t>(limit, config_.block_frames);
}

ReplayFeeder::~ReplayFeeder() { stop(); }

void ReplayFeeder::start() {
  if (thread_.joinable()) throw std::logic_error("replay: already started");
  thread_ = std::thread([this] {
    rt::name_this_thread("jali-replay");
    run();
  });
  if (config_.realtime_priority > 0) {
    const std::string refused = rt::set_fifo_priority(thread_, config_.realtime_priority);
    scheduling_ = rt::scheduling_text(config_.realtime_priority, refused);
  }
}

void ReplayFeeder::join() noexcept {
  if (thread_.joinable()) thread_.join();
}

void ReplayFeeder::stop() noexcept {
  abort_.store(true, std::memory_order_release);
  drained_.ring();
  join();
  for (auto& c : cursors_) c.stream.input->set_consumption_listener(nullptr);
}

bool ReplayFeeder::push_block(Cursor& c, std::int64_t now_ns) noexcept {
  StreamInput& in = *c.stream.input;
  const std::size_t total = c.stream.samples.size();
  const std::size_t n = std::min(config_.block_frames, total - c.next_sample);
  const std::uint64_t block_end = c.next_sample + n;
  // Phonemes the aligner has by the end of this block go first (outside the real-time scope:
  // ingest is not the audio thread), so the worker holds them when the audio comes.
  while (c.next_phoneme < c.release.size() &&
         (c.release[c.next_phoneme] < block_end || block_end == total)) {
    const PhonemeEvent& e = c.stream.phonemes[c.next_phoneme];
    const PhonemeKind kind = c.stream.kinds.empty() ? PhonemeKind::Final : c.stream.kinds[c.next_phoneme];
    if (kind == PhonemeKind::Final)
      in.push_phoneme(e, c.release[c.next_phoneme]);
    else
      in.push_tentative(e, kind == PhonemeKind::TentativeFirst, c.release[c.next_phoneme]);
    ++c.next_phoneme;
  }
  if (n > 0) {
    rt::RealtimeScope scope;
    in.push_audio(c.stream.samples.subspan(c.next_sample, n), c.next_sample, now_ns);
  }
  c.next_sample = block_end;
  if (c.next_sample >= total) {
    in.end_of_input(rt::steady_now_ns());
    c.ended = true;
    return false;
  }
  return true;
}

std::int64_t ReplayFeeder::next_due(const Cursor& c, std::int64_t start_ns) const noexcept {
  const double rate = c.stream.input->sample_rate();
  const std::size_t end = std::min(c.next_sample + config_.block_frames, c.stream.samples.size());
  return start_ns + c.offset_ns + static_cast<std::int64_t>(1e9 * static_cast<double>(end) / rate);
}

void ReplayFeeder::run() noexcept {
  if (config_.realtime)
    run_realtime();
  else
    run_as_fast_as_possible();
  if (abort_.load(std::memory_order_acquire))
    for (Cursor& c : cursors_)
      if (!c.ended) {
        c.stream.input->end_of_input(rt::steady_now_ns());
        c.ended = true;
      }
  done_.store(true, std::memory_order_release);
}

void ReplayFeeder::run_realtime() noexcept {
  const std::int64_t start = rt::steady_now_ns();
  const auto tick = static_cast<std::int64_t>(config_.tick_seconds * 1e9);
  for (Cursor& c : cursors_) c.due_ns = next_due(c, start);
  std::size_t open = cursors_.size();
  std::int64_t last_wake = start;
  while (open > 0 && !abort_.load(std::memory_order_acquire)) {
    std::int64_t due = INT64_MAX;  // the earliest due block among the open streams
    for (const Cursor& c : cursors_)
      if (!c.ended) due = std::min(due, c.due_ns);
    due = std::max(due, last_wake + tick);
    const std::int64_t now = rt::steady_now_ns();
    if (due > now) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
    const std::int64_t t = rt::steady_now_ns();
    last_wake = t;
    std::uint32_t blocks = 0;
    for (Cursor& c : cursors_) {
      if (c.ended || c.due_ns > t) continue;
      ++blocks;
      if (!push_block(c, t))
        --open;
      else
        c.due_ns = next_due(c, start);
    }
    if (ticks_.enabled()) ticks_.push({t, rt::steady_now_ns(), blocks});
  }
}

// Refills the stream up to its limit in one visit, with one clock read: a worker marks it once
// drained, so a visit pushes the whole limit. One visit per block (a clock read and a look at the
// worker's consumption count each) cost the feeder a quarter of the process in --max.
void ReplayFeeder::refill(Cursor& c, std::size_t& open) noexcept {
  if (c.ended) return;
  const std::uint64_t limit = ahead_limit(c);
  std::uint64_t in_flight = c.stream.input->unconsumed_frames();  // no mark: the pushes marked it
  if (in_flight + config_.block_frames > limit) return;
  const std::int64_t now = rt::steady_now_ns();
  for (; in_flight + config_.block_frames <= limit; in_flight += config_.block_frames)
    if (!push_block(c, now)) {
      --open;
      return;
    }
}

void ReplayFeeder::run_as_fast_as_possible() noexcept {
  std::size_t open = cursors_.size();
  for (Cursor& c : cursors_) refill(c, open);
  // Then only the streams a worker marked as drained: no look at the others' consumption (a
  // cache miss each, on a line the workers write).
  while (open > 0 && !abort_.load(std::memory_order_acquire)) {
    drained_.wait();
    drained_.take([this, &open](std::uint32_t slot) { refill(cursors_[slot], open); });
  }
}

}  // namespace jali::engine
