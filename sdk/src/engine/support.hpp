#pragma once
// Small pieces of the engine with no knowledge of the graph: hashing and tick times,
// message-type ids parsed once, and two allocation-free queues.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "mcdt/packet.hpp"

namespace mcdt::engine_detail {

/// FNV-1a 64: portable, fixed hash (std::hash is implementation-defined).
std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h = 14695981039346656037ull);
/// Per-node seed: FNV-1a over the run seed (8 bytes, little-endian) then the node name.
std::uint64_t node_seed(std::uint64_t run_seed, const std::string& node_name);
/// Time of tick k: offset + round(k * 1e9 / hz), computed from k (no accumulated drift).
TimeNs tick_time(TimeNs offset, double hz, std::uint64_t k);
/// Steady clock in ns.
inline TimeNs steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// A port's message type, parsed from "name/version" once so that checking an emitted
/// packet is an int compare plus a short memcmp.
struct TypeId {
  std::string id;
  std::string name;
  int version = 0;
  static TypeId parse(const std::string& id);
  bool matches(const MessageType& t) const { return t.version == version && t.name == name; }
};

/// Fixed-capacity FIFO of packets with their arrival order; no allocation after reset().
class PacketRing {
 public:
  void reset(std::size_t capacity) {
    cap_ = capacity < 1 ? 1 : capacity;
    buf_.assign(cap_, Packet());
    seq_.assign(cap_, 0);
    head_ = count_ = 0;
  }
  std::size_t capacity() const { return cap_; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == cap_; }
  void push(Packet p, std::uint64_t seq) {
    std::size_t i = head_ + count_;
    if (i >= cap_) i -= cap_;
    buf_[i] = std::move(p);
    seq_[i] = seq;
    ++count_;
  }
  Packet pop() {
    Packet p = std::move(buf_[head_]);
    buf_[head_] = Packet();
    if (++head_ == cap_) head_ = 0;
    --count_;
    return p;
  }
  const Packet& front() const { return buf_[head_]; }
  std::uint64_t front_seq() const { return seq_[head_]; }
  void clear() {
    while (!empty()) (void)pop();
  }

 private:
  std::vector<Packet> buf_;
  std::vector<std::uint64_t> seq_;
  std::size_t cap_ = 1, head_ = 0, count_ = 0;
};

/// A FIFO of node indices that grows (amortised) and never shrinks: no allocation in
/// steady state.
class IndexQueue {
 public:
  bool empty() const { return count_ == 0; }
  void push(std::uint32_t v) {
    if (count_ == buf_.size()) grow();
    std::size_t i = head_ + count_;
    if (i >= buf_.size()) i -= buf_.size();
    buf_[i] = v;
    ++count_;
  }
  std::uint32_t pop() {
    std::uint32_t v = buf_[head_];
    if (++head_ == buf_.size()) head_ = 0;
    --count_;
    return v;
  }

 private:
  void grow() {
    std::vector<std::uint32_t> nb(buf_.empty() ? 64 : buf_.size() * 2);
    for (std::size_t i = 0; i < count_; ++i) nb[i] = buf_[(head_ + i) % buf_.size()];
    buf_ = std::move(nb);
    head_ = 0;
  }
  std::vector<std::uint32_t> buf_;
  std::size_t head_ = 0, count_ = 0;
};

/// Scheduled work of both schedulers (the deterministic event queue and the realtime
/// timer), ordered by (time, insertion counter).
struct Event {
  enum Kind : std::uint8_t { kTick, kComplete, kDeliverOut, kDeliverIn };
  TimeNs t = 0;
  std::uint64_t seq = 0;
  Kind kind = kTick;
  std::uint32_t node = 0;
  std::uint32_t port = 0;
  std::uint64_t k = 0;  ///< tick number
  Packet packet;
};
struct EventLater {
  bool operator()(const Event& a, const Event& b) const {
    return a.t != b.t ? a.t > b.t : a.seq > b.seq;
  }
};

}  // namespace mcdt::engine_detail
