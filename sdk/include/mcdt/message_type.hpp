#pragma once
/// \file
/// Message type identity: a registered name and version, never typeid.
///
/// type_info is unreliable across dlopen() boundaries, so every payload type that may
/// travel on a port declares its identity as data:
///
/// \code
///   struct MyThing { double x; };
///   MCDT_DECLARE_MESSAGE(MyThing, "acme.MyThing", 1);   // at namespace scope, in a header
/// \endcode
///
/// Ports compare the full id "acme.MyThing/1": a producer and a consumer built against
/// different versions of a message cannot be connected.

#include <string>
#include <string_view>

namespace mcdt {

/// Identity of a message type as it appears in descriptors and YAML errors.
struct MessageType {
  std::string_view name;  ///< e.g. "mcdt.Detections"
  int version = 0;

  /// "mcdt.Detections/1"
  std::string id() const { return std::string(name) + "/" + std::to_string(version); }
  friend bool operator==(const MessageType& a, const MessageType& b) {
    return a.version == b.version && a.name == b.name;
  }
  friend bool operator!=(const MessageType& a, const MessageType& b) { return !(a == b); }
};

/// Specialised by MCDT_DECLARE_MESSAGE for every payload type.
template <class T>
struct MessageTraits;  // undefined: a type without MCDT_DECLARE_MESSAGE cannot travel

template <class T>
constexpr MessageType message_type() {
  return MessageType{MessageTraits<T>::kName, MessageTraits<T>::kVersion};
}

}  // namespace mcdt

/// Declares the wire identity of a payload type. Use at global namespace scope.
#define MCDT_DECLARE_MESSAGE(Type, NameString, Version)              \
  template <>                                                        \
  struct mcdt::MessageTraits<Type> {                                 \
    static constexpr std::string_view kName = NameString;            \
    static constexpr int kVersion = Version;                         \
  }
