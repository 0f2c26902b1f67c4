#pragma once
// Names of enum values: one constexpr table per enum, from which both directions derive, so a
// name is written once and readers, writers, messages and --help lists agree.
//
// An enum E takes part by declaring, next to E and in the same namespace,
//
//   inline constexpr EnumName<E> kENames[] = {{E::kA, "a"}, {E::kB, "b"}};
//   constexpr EnumTable<E> EnumNames(E) { return kENames; }
//
// (found by argument-dependent lookup). Then ToString(e) is e's name and FromString<E>(s, field)
// is the value named s, or throws InputError with the one-line message
//
//   field = "s" is not one of: a, b
//
// listing the table's names in table order.

#include <algorithm>
#include <cctype>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include "core/excerpt.hpp"
#include "core/math.hpp"

namespace smctune {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

template <class E>
using EnumTable = std::span<const EnumName<E>>;

/// An enum with a name table (see above).
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  { EnumNames(e) } -> std::convertible_to<EnumTable<E>>;
};

/// The name of e. A value missing from its table is a programming error (std::logic_error).
template <NamedEnum E>
std::string ToString(E e) {
  for (const EnumName<E>& n : EnumNames(E{}))
    if (n.value == e) return std::string(n.name);
  throw std::logic_error("enum value " + std::to_string(static_cast<long long>(e)) +
                         " has no name in its table");
}

/// "a, b, c": every name of E in table order.
template <NamedEnum E>
std::string EnumNameList(std::string_view separator = ", ") {
  std::string out;
  for (const EnumName<E>& n : EnumNames(E{})) {
    if (!out.empty()) out += separator;
    out += n.name;
  }
  return out;
}

/// The value of E named s (ASCII case-insensitively if ignore_case); throws InputError
/// `field = "s" is not one of: <names>` otherwise.
template <NamedEnum E>
E FromString(std::string_view s, std::string_view field, bool ignore_case = false) {
  const auto same = [ignore_case](std::string_view a, std::string_view b) {
    if (!ignore_case) return a == b;
    return std::ranges::equal(
        a, b, [](unsigned char x, unsigned char y) { return std::tolower(x) == std::tolower(y); });
  };
  for (const EnumName<E>& n : EnumNames(E{}))
    if (same(n.name, s)) return n.value;
  throw InputError(std::string(field) + " = \"" + Excerpt(std::string(s)) +
                   "\" is not one of: " + EnumNameList<E>());
}

}  // namespace smctune
