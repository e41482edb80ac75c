#pragma once
// An OSC receiver inside the test process, for tests that check what `jali` publishes down to
// the argument values and time tags (liblo's oscdump prints neither the tag nor exact floats):
// a UDP socket on a free loopback port, read on a thread of its own, decoded with our strict
// decoder. Keeps every message with its bundle's time tag and the wall time it arrived.
// A test that receives on a port takes the devices_and_ports lock (tests/CMakeLists.txt): its
// test case must be tagged [devices_and_ports], and the receiver fails a test that is not.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "net/osc_reader.h"
#include "runtime/sinks/publisher.h"
#include "runtime/rt/wall_clock.h"
#include "net/udp_socket.h"

namespace jali::test {

struct ReceivedMessage {
  std::string address;
  std::string types;
  std::vector<double> numbers;       // the numeric arguments, in order
  std::vector<std::string> strings;  // the string arguments, in order
  std::int64_t tag_unix_ns = 0;      // the enclosing bundle's time tag
  std::int64_t arrival_unix_ns = 0;  // system clock when the datagram was read
  std::int64_t arrival_steady_ns = 0;  // the same instant on steady_clock
};

class OscReceiver {
 public:
  OscReceiver()
      : socket_(net::UdpSocket::bound(net::parse_endpoint("127.0.0.1:0"))),
        port_(socket_.local_endpoint().port()),
        thread_([this] { run(); }) {
    require_port_lock();
  }
  ~OscReceiver() {
    stop_.store(true);
    thread_.join();
  }
  OscReceiver(const OscReceiver&) = delete;
  OscReceiver& operator=(const OscReceiver&) = delete;

  std::uint16_t port() const { return port_; }
  std::string endpoint() const { return "127.0.0.1:" + std::to_string(port_); }

  std::vector<ReceivedMessage> messages() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  std::vector<ReceivedMessage> messages(const std::string& address) const {
    std::vector<ReceivedMessage> out;
    for (auto& m : messages())
      if (m.address == address) out.push_back(m);
    return out;
  }
  std::uint64_t malformed() const { return malformed_.load(); }

  // Waits until `count` messages to `address` have arrived (or the timeout passed).
  bool wait_for(const std::string& address, std::size_t count,
                std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (messages(address).size() < count) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

 private:
  // Without the tag, ctest runs the test beside the ones the lock keeps apart (`jali bench`
  // holding a CPU at SCHED_FIFO 99, the JACK tests, other receivers), where the receiving thread
  // can be starved and datagrams lost or late. A non-fatal failure: the constructor must not
  // throw once the thread runs.
  static void require_port_lock() {
    const std::string name = Catch::getResultCapture().getCurrentTestName();
    const auto& tests = Catch::getRegistryHub().getTestCaseRegistry().getAllTests();
    const auto test = std::find_if(tests.begin(), tests.end(), [&](const auto& t) { return t.name == name; });
    const bool tagged = test != tests.end() && std::find(test->lcaseTags.begin(), test->lcaseTags.end(),
                                                         "devices_and_ports") != test->lcaseTags.end();
    if (!tagged) FAIL_CHECK("test case \"" << name << "\" uses an OscReceiver: tag it [devices_and_ports]");
  }

  struct Collector final : net::OscHandler {
    std::vector<ReceivedMessage>* out = nullptr;
    std::int64_t arrival = 0, arrival_steady = 0;
    void on_message(const net::OscMessage& m, net::TimeTag tag) noexcept override {
      ReceivedMessage r;
      r.address = std::string(m.address());
      r.types = std::string(m.types());
      for (auto rd = m.reader(); !rd.done();) {
        const net::OscArgument a = rd.next();
        if (a.is_number()) r.numbers.push_back(a.as_double());
        if (a.type == 's' || a.type == 'S') r.strings.emplace_back(a.s);
      }
      r.tag_unix_ns = tag.to_unix_ns();
      r.arrival_unix_ns = arrival;
      r.arrival_steady_ns = arrival_steady;
      out->push_back(std::move(r));
    }
  };

  void run() {
    std::vector<std::byte> buf(65536);
    while (!stop_.load()) {
      const long n = socket_.receive(buf, 50);
      if (n <= 0) continue;
      const std::int64_t arrival = rt::unix_now_ns();
      const std::int64_t arrival_steady = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                              std::chrono::steady_clock::now().time_since_epoch())
                                              .count();
      std::vector<ReceivedMessage> got;
      Collector c;
      c.out = &got;
      c.arrival = arrival;
      c.arrival_steady = arrival_steady;
      if (net::decode_osc(std::span<const std::byte>(buf.data(), static_cast<std::size_t>(n)), c) !=
          net::OscError::None) {
        malformed_.fetch_add(1);
        continue;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      messages_.insert(messages_.end(), got.begin(), got.end());
    }
  }

  net::UdpSocket socket_;
  std::uint16_t port_;
  mutable std::mutex mutex_;
  std::vector<ReceivedMessage> messages_;
  std::atomic<std::uint64_t> malformed_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: starts once everything it reads is built
};

}  // namespace jali::test
