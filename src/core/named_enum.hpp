#pragma once
// Enums that users spell as names: in settings files, --set overrides, command-line flags
// and messages. One table per enum, EnumNames<E>, serves reading, writing and the list of
// choices, so a new value is named in one place.
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "core/error.hpp"

namespace ffr {

/// Specialise for an enum E with
/// `static constexpr std::pair<std::string_view, E> names[] = {{"name", E::value}, ...};`.
template <class E>
struct EnumNames;

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires { EnumNames<E>::names; };

/// The name of `value` ("" for a value the table lacks).
template <NamedEnum E>
std::string name_of(E value) {
  for (const auto& [name, known] : EnumNames<E>::names) {
    if (known == value) return std::string(name);
  }
  return {};
}

/// The value called `name`, if any (names are case-sensitive).
template <NamedEnum E>
constexpr std::optional<E> value_named(std::string_view name) {
  for (const auto& [known, value] : EnumNames<E>::names) {
    if (known == name) return value;
  }
  return std::nullopt;
}

/// The names for a message: "a, b or c".
template <NamedEnum E>
std::string name_choices() {
  std::string text;
  const auto& names = EnumNames<E>::names;
  const std::size_t count = std::extent_v<std::remove_reference_t<decltype(names)>>;
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) text += i + 1 == count ? " or " : ", ";
    text += names[i].first;
  }
  return text;
}

/// "'NAME' is unknown: use ...": what every refusal of a name says.
template <NamedEnum E>
std::string unknown_name(const std::string& name) {
  return "'" + name + "' is unknown: use " + name_choices<E>();
}

/// The value called `name`; throws Error "WHAT 'NAME' is unknown: use ..." naming the
/// choices, `what` being the setting or flag ("setting 'learn.algo' =", "--methods:").
template <NamedEnum E>
E parse_name(const std::string& what, const std::string& name) {
  if (const std::optional<E> value = value_named<E>(name)) return *value;
  throw Error(what + " " + unknown_name<E>(name));
}

}  // namespace ffr
