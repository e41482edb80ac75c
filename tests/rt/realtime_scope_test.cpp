// The harness itself: a RealtimeScope must see allocations, frees and locks made inside it
// (positive controls), and nothing made outside it or on other threads. Without this, a
// "zero allocations" assertion elsewhere could pass because nothing was being counted.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <shared_mutex>
#include <thread>
#include <vector>

#include "runtime/rt/realtime_scope.h"

using namespace jali::rt;

namespace {
void* volatile g_sink = nullptr;  // volatile: the compiler may not elide the malloc/free pair
}

TEST_CASE("realtime probes are installed in the test binary", "[rt][realtime]") {
  REQUIRE((installed_probes() & kAllocationProbe) != 0);
  REQUIRE((installed_probes() & kLockProbe) != 0);
}

TEST_CASE("allocations and frees inside a realtime scope are counted", "[rt][realtime]") {
  reset_realtime_counters();
  {
    RealtimeScope rt;
    g_sink = std::malloc(32);
    std::free(g_sink);
    auto* p = new std::vector<int>(100);  // new of the vector and of its buffer
    g_sink = p;
    delete p;
  }
  const RealtimeCounters c = realtime_counters();
  CHECK_FALSE(in_realtime_scope());
  CHECK(c.allocations >= 3);
  CHECK(c.frees >= 3);
  CHECK(c.scopes == 1);
}

TEST_CASE("locks inside a realtime scope are counted", "[rt][realtime]") {
  std::mutex m;
  std::shared_mutex sm;
  bool got_try_lock = false;
  reset_realtime_counters();
  {
    RealtimeScope rt;
    m.lock();
    m.unlock();
    got_try_lock = m.try_lock();
    if (got_try_lock) m.unlock();
    sm.lock_shared();
    sm.unlock_shared();
  }
  const RealtimeCounters c = realtime_counters();
  CHECK(got_try_lock);
  CHECK(c.locks >= 3);
  CHECK(c.allocations == 0);
}

TEST_CASE("nothing is counted outside a scope or on other threads", "[rt][realtime]") {
  std::mutex m;
  std::atomic<int> step{0};
  // The other thread exists before the scope opens, so creating it is not counted either.
  std::thread other([&] {
    while (step.load() != 1) std::this_thread::yield();
    std::vector<int> v(1000);
    g_sink = v.data();
    { std::lock_guard lock(m); }
    step.store(2);
  });
  reset_realtime_counters();
  g_sink = std::malloc(64);
  std::free(g_sink);
  { std::lock_guard lock(m); }
  {
    RealtimeScope rt;  // this thread is real-time while the other allocates and locks
    step.store(1);
    while (step.load() != 2) std::this_thread::yield();
  }
  const RealtimeCounters c = reset_realtime_counters();
  other.join();
  CHECK(c.scopes == 1);
  CHECK(c.allocations == 0);
  CHECK(c.frees == 0);
  CHECK(c.locks == 0);
}

TEST_CASE("scopes nest and count once", "[rt][realtime]") {
  reset_realtime_counters();
  {
    RealtimeScope a;
    bool inner = false;
    {
      RealtimeScope b;
      inner = in_realtime_scope();
    }
    const bool after_inner = in_realtime_scope();
    CHECK(inner);
    CHECK(after_inner);
  }
  CHECK_FALSE(in_realtime_scope());
  CHECK(realtime_counters().scopes == 1);
}
