// Scoped enums whose enumerators are single bits (fault sets): the bit of an enumerator, a test,
// and the lowest set bit as the enumerator it is. The set itself is the underlying integer
// (what goes on the wire), so it stays a plain value in structs and frames.
#pragma once
#include <type_traits>

namespace jtf {

template <class Enum>
requires std::is_enum_v<Enum>
constexpr std::underlying_type_t<Enum> bit(Enum e) {
  return static_cast<std::underlying_type_t<Enum>>(e);
}

template <class Enum>
requires std::is_enum_v<Enum>
constexpr bool has(std::underlying_type_t<Enum> bits, Enum e) { return (bits & bit(e)) != 0; }

// The lowest set bit of `bits` (the first to report), or the enumerator 0 when none is set.
template <class Enum>
requires std::is_enum_v<Enum>
constexpr Enum lowest_bit(std::underlying_type_t<Enum> bits) {
  using Bits = std::underlying_type_t<Enum>;
  return static_cast<Enum>(static_cast<Bits>(bits & static_cast<Bits>(~bits + 1u)));
}

}  // namespace jtf
