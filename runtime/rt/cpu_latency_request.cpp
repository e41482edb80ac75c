#include "runtime/rt/cpu_latency_request.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <utility>

namespace jali::rt {

namespace {
constexpr const char* kDevice = "/dev/cpu_dma_latency";
}

CpuLatencyRequest::CpuLatencyRequest(int microseconds) : microseconds_(microseconds) {
  if (microseconds < 0) return;
  const int fd = ::open(kDevice, O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    refused_ = std::string(kDevice) + ": " + std::strerror(errno);
    return;
  }
  // The device takes the value as a binary 32-bit integer (or as hex text).
  const std::int32_t value = microseconds;
  if (::write(fd, &value, sizeof value) != static_cast<ssize_t>(sizeof value)) {
    refused_ = std::string(kDevice) + ": write: " + std::strerror(errno);
    ::close(fd);
    return;
  }
  fd_ = fd;
}

CpuLatencyRequest::~CpuLatencyRequest() { release(); }

CpuLatencyRequest::CpuLatencyRequest(CpuLatencyRequest&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), microseconds_(other.microseconds_), refused_(std::move(other.refused_)) {}

CpuLatencyRequest& CpuLatencyRequest::operator=(CpuLatencyRequest&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = std::exchange(other.fd_, -1);
    microseconds_ = other.microseconds_;
    refused_ = std::move(other.refused_);
  }
  return *this;
}

void CpuLatencyRequest::release() noexcept {
  if (fd_ >= 0) ::close(fd_);  // closing the file withdraws the request
  fd_ = -1;
}

std::string CpuLatencyRequest::text() const {
  if (microseconds_ < 0) return "CPU latency QoS not requested";
  const std::string asked = "CPU latency QoS " + std::to_string(microseconds_) + " us";
  if (!granted()) return asked + " not granted (" + refused_ + ")";
  return microseconds_ == 0 ? asked + " (idle CPUs poll)" : asked;
}

int current_cpu_latency_limit_us() noexcept {
  // Reading the device gives the current limit; opening it adds a request at the default
  // (the loosest value), which changes nothing.
  const int fd = ::open(kDevice, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  std::int32_t value = -1;
  const bool ok = ::read(fd, &value, sizeof value) == static_cast<ssize_t>(sizeof value);
  ::close(fd);
  return ok ? value : -1;
}

}  // namespace jali::rt
