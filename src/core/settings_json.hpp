#pragma once
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>

#include "core/error.hpp"
#include "core/named_enum.hpp"

namespace ffr {

/// Generic strict JSON mapping for settings structs. `visit_all(s, visit)` calls
/// visit(section, key, field) for every field; this one list drives writing, reading and
/// the unknown-key check, so a new setting is added in one place.

/// Throws Error "setting 'KEY' = VALUE is out of range: RULE" unless `condition` holds.
void require_setting(bool condition, const std::string& key, const std::string& rule, double value);

/// `value` as JSON text for a message; bytes that are not UTF-8 (a --set value may hold
/// any) are shown as U+FFFD instead of making the message itself fail.
inline std::string json_text(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

/// Whether `text` is UTF-8: settings are written back as JSON, which holds nothing else.
inline bool is_utf8(const std::string& text) {
  try {
    return !nlohmann::json(text).dump().empty();
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

/// Whether the JSON integer `value` is a value of T: nlohmann would narrow it silently.
template <class T>
bool integer_fits(const nlohmann::json& value) {
  constexpr auto max = static_cast<std::uint64_t>(std::numeric_limits<T>::max());
  if (value.is_number_unsigned()) return value.get<std::uint64_t>() <= max;
  const auto x = value.get<std::int64_t>();
  if constexpr (std::is_unsigned_v<T>) return x >= 0 && static_cast<std::uint64_t>(x) <= max;
  else return x >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) && x <= static_cast<std::int64_t>(max);
}

/// Whether `value.get<T>()` gives `value` itself. nlohmann converts any number to any
/// arithmetic type: 2.5 would become the int 2, and 1e30 an integer by undefined behaviour.
/// Integers (and lists of them, at any depth) must be JSON integers in T's range; other
/// types are left to nlohmann's own type checks.
template <class T>
bool converts_exactly(const nlohmann::json& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value.is_boolean();
  } else if constexpr (std::is_integral_v<T>) {
    return value.is_number_integer() && integer_fits<T>(value);
  } else if constexpr (requires { typename T::value_type; } && !std::is_same_v<T, std::string> &&
                       !std::is_same_v<T, nlohmann::json>) {
    if (!value.is_array()) return false;
    for (const nlohmann::json& item : value) {
      if (!converts_exactly<typename T::value_type>(item)) return false;
    }
    return true;
  } else {
    return true;
  }
}

/// A field as JSON: an enum by its name, anything else as nlohmann writes it.
template <class T>
nlohmann::json setting_json(const T& field) {
  if constexpr (NamedEnum<T>) return name_of(field);
  else return field;
}

template <class T>
void read_setting(const nlohmann::json& value, const std::string& key, T& field) {
  bool ok;
  std::string expected;
  if constexpr (NamedEnum<T>) {
    if (value.is_string()) {
      field = parse_name<T>("setting '" + key + "' =", value.get<std::string>());
      return;
    }
    ok = false, expected = "one of " + name_choices<T>();
  } else if constexpr (std::is_same_v<T, bool>) {
    ok = value.is_boolean(), expected = "true or false";
  } else if constexpr (std::is_integral_v<T>) {
    ok = value.is_number_integer(), expected = "an integer";
    if (ok && !integer_fits<T>(value)) {
      throw Error("setting '" + key + "' = " + json_text(value) + " does not fit its type (" +
                  std::to_string(std::numeric_limits<T>::min()) + " to " + std::to_string(std::numeric_limits<T>::max()) +
                  ")");
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    ok = value.is_number(), expected = "a number";
  } else {
    ok = value.is_string() && is_utf8(value.get_ref<const std::string&>()), expected = "a string of UTF-8 text";
  }
  if (!ok) throw Error("setting '" + key + "' must be " + expected + ", got " + json_text(value));
  if constexpr (!NamedEnum<T>) field = value.get<T>();
}

template <class Settings, class VisitAll>
nlohmann::json settings_to_json(const Settings& s, VisitAll visit_all) {
  nlohmann::json j = nlohmann::json::object();
  visit_all(s, [&](const char* section, const char* key, const auto& field) { j[section][key] = setting_json(field); });
  return j;
}

/// Reads every key present in `j` into `s`; unknown sections or keys are errors.
template <class Settings, class VisitAll>
void settings_from_json(const nlohmann::json& j, Settings& s, VisitAll visit_all) {
  if (!j.is_object()) throw Error("settings must be a JSON object");
  const nlohmann::json known = settings_to_json(Settings{}, visit_all);
  for (const auto& [section, entries] : j.items()) {
    if (!known.contains(section)) throw Error("unknown settings section '" + section + "'");
    if (!entries.is_object()) throw Error("settings section '" + section + "' must be an object");
    for (const auto& [key, value] : entries.items()) {
      if (!known[section].contains(key)) throw Error("unknown setting '" + section + "." + key + "'");
    }
  }
  visit_all(s, [&](const char* section, const char* key, auto& field) {
    if (j.contains(section) && j[section].contains(key)) {
      read_setting(j[section][key], std::string(section) + "." + key, field);
    }
  });
}

}  // namespace ffr
