#pragma once
// One table per enum gives both directions of its names: `to_string(E)` and `parse_<enum>(text)`
// are written as one-line calls of enum_name / parse_enum over that table, so the names a user types,
// the names written to files and the list in an error message cannot drift apart. Parsing ignores
// ASCII case; a table may hold aliases after a value's canonical name (to_string gives the first).

#include <cctype>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace georeg {

template <class Enum>
struct EnumName {
  Enum value;
  const char* name;
};

/// The first name that `table` gives `value`, or "?" for a value outside it.
template <class Enum, std::size_t N>
const char* enum_name(const EnumName<Enum> (&table)[N], Enum value) {
  for (const EnumName<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

namespace detail {
inline bool iequals_ascii(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  }
  return true;
}
}  // namespace detail

/// "a, b or c": the canonical names of `table` (aliases left out).
template <class Enum, std::size_t N>
std::string enum_choices(const EnumName<Enum> (&table)[N]) {
  std::string list;
  std::size_t written = 0, total = 0;
  for (std::size_t i = 0; i < N; ++i) total += enum_name(table, table[i].value) == table[i].name;
  for (std::size_t i = 0; i < N; ++i) {
    if (enum_name(table, table[i].value) != table[i].name) continue;  // an alias
    if (written > 0) list += written + 1 == total ? " or " : ", ";
    list += table[i].name;
    ++written;
  }
  return list;
}

/// The value `text` names in `table`; throws std::invalid_argument
/// "unknown <what> '<text>' (expected a, b or c)" otherwise.
template <class Enum, std::size_t N>
Enum parse_enum(const EnumName<Enum> (&table)[N], std::string_view text, const char* what) {
  for (const EnumName<Enum>& entry : table) {
    if (detail::iequals_ascii(text, entry.name)) return entry.value;
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(text) + "' (expected " +
                              enum_choices(table) + ")");
}

}  // namespace georeg
