#pragma once
// The one way an enum's values get names, for every library: a table of (value, name) pairs read
// in both directions, with the same "unknown X 'y' (expected 'a' or 'b')" message wherever a name
// is parsed (scene files, flags, cache keys, statistics).

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "core/error.h"

namespace lmm {

template <typename Enum>
struct EnumName {
  Enum value;
  std::string_view name;
};

template <typename Enum, size_t N>
class EnumNames {
 public:
  // `what` names the setting in messages: "shadow mode", "caustic weight".
  constexpr EnumNames(std::string_view what, std::array<EnumName<Enum>, N> entries)
      : what_(what), entries_(entries) {}

  std::string_view what() const { return what_; }

  std::optional<Enum> find(std::string_view name) const {
    for (const EnumName<Enum>& e : entries_)
      if (e.name == name) return e.value;
    return std::nullopt;
  }

  // Every value is in the table (a missing one is a programming error the tests catch).
  std::string_view name(Enum value) const {
    for (const EnumName<Enum>& e : entries_)
      if (e.value == value) return e.name;
    return "unknown";
  }

  // "'a', 'b' or 'c'"
  std::string expected() const {
    std::string list;
    for (size_t i = 0; i < N; ++i) {
      if (i > 0) list += i + 1 == N ? " or " : ", ";
      list.append("'").append(entries_[i].name).append("'");
    }
    return list;
  }

  // "unknown shadow mode 'x' (expected 'straight' or 'refracted')"
  std::string unknown_message(std::string_view name) const {
    return "unknown " + std::string(what_) + " '" + std::string(name) + "' (expected " +
           expected() + ")";
  }

  // Throws UsageError with unknown_message() for a name not in the table.
  Enum parse(std::string_view name) const {
    if (const std::optional<Enum> value = find(name)) return *value;
    throw UsageError(unknown_message(name));
  }

  const std::array<EnumName<Enum>, N>& entries() const { return entries_; }

 private:
  std::string_view what_;
  std::array<EnumName<Enum>, N> entries_;
};

}  // namespace lmm
