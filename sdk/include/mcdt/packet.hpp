#pragma once
/// \file
/// Packet: an immutable payload behind a shared pointer, plus its Stamp.
///
/// Packets are cheap to copy (one reference count). The payload is const: a node that
/// wants to change data makes a new message. Typed access checks the registered type:
///
/// \code
///   auto pkt = mcdt::make_packet(mcdt::Scalar{2.0}, stamp);
///   const mcdt::Scalar* s = pkt.get<mcdt::Scalar>();   // nullptr if it is another type
/// \endcode

#include <memory>
#include <utility>

#include "mcdt/message_type.hpp"
#include "mcdt/stamp.hpp"

namespace mcdt {

class Packet {
 public:
  Packet() = default;
  Packet(std::shared_ptr<const void> payload, MessageType type, Stamp stamp)
      : payload_(std::move(payload)), type_(type), stamp_(stamp) {}

  bool empty() const { return payload_ == nullptr; }
  explicit operator bool() const { return !empty(); }
  const Stamp& stamp() const { return stamp_; }
  const MessageType& type() const { return type_; }

  /// The payload as T, or nullptr when empty or of another registered type.
  template <class T>
  const T* get() const {
    if (!payload_ || type_ != message_type<T>()) return nullptr;
    return static_cast<const T*>(payload_.get());
  }

  /// Shares ownership of the payload as T (nullptr on type mismatch).
  template <class T>
  std::shared_ptr<const T> share() const {
    if (!get<T>()) return nullptr;
    return std::static_pointer_cast<const T>(payload_);
  }

  /// Same payload, new stamp (cheap: no copy of the data).
  Packet restamped(const Stamp& s) const { return Packet(payload_, type_, s); }

 private:
  std::shared_ptr<const void> payload_;
  MessageType type_{};
  Stamp stamp_{};
};

/// Wraps a value into a packet. The payload is allocated with std::make_shared; since
/// libraries are never unloaded while a run holds packets, a packet made inside a plugin
/// is safe for the whole run (see docs/plugin-guide.md, "lifetimes").
template <class T>
Packet make_packet(T value, const Stamp& stamp) {
  return Packet(std::make_shared<const T>(std::move(value)), message_type<T>(), stamp);
}

template <class T>
Packet make_packet(std::shared_ptr<const T> value, const Stamp& stamp) {
  return Packet(std::move(value), message_type<T>(), stamp);
}

}  // namespace mcdt
