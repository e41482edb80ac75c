#include "net/datagram_batch.h"

#include <cstring>

namespace jali::net {

DatagramBatch::DatagramBatch(UdpSocket& socket, std::size_t max_bytes) : socket_(&socket), bytes_(max_bytes) {}

bool DatagramBatch::add(std::span<const std::byte> datagram, const Endpoint& to, SendCounts& counts) noexcept {
  const bool sent_first = count_ > 0 && (datagram.size() > bytes_.size() || count_ == UdpSocket::kMaxBatch ||
                                         used_ + datagram.size() > bytes_.size());
  if (sent_first) send(counts);
  if (datagram.size() > bytes_.size()) {
    const OutgoingDatagram alone{datagram, &to};
    socket_->send_many(std::span<const OutgoingDatagram>(&alone, 1), counts);
    return true;
  }
  std::byte* at = bytes_.data() + used_;
  if (!datagram.empty()) std::memcpy(at, datagram.data(), datagram.size());
  datagrams_[count_++] = {std::span<const std::byte>(at, datagram.size()), &to};
  used_ += datagram.size();
  return sent_first;
}

void DatagramBatch::send(SendCounts& counts) noexcept {
  if (count_ == 0) return;
  socket_->send_many(std::span<const OutgoingDatagram>(datagrams_, count_), counts);
  count_ = 0;
  used_ = 0;
}

}  // namespace jali::net
