#include "core/stats.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "core/json.h"

namespace lmm {

Stats::Section::Section() : stats(std::make_unique<Stats>()) {}
Stats::Section::Section(const Section& other)
    : stats(other.stats ? std::make_unique<Stats>(*other.stats) : nullptr) {}
Stats::Section& Stats::Section::operator=(const Section& other) {
  if (this != &other) stats = other.stats ? std::make_unique<Stats>(*other.stats) : nullptr;
  return *this;
}
Stats::Section::Section(Section&&) noexcept = default;
Stats::Section& Stats::Section::operator=(Section&&) noexcept = default;
Stats::Section::~Section() = default;

Stats::Entry* Stats::find(std::string_view key) {
  auto it =
      std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.key == key; });
  return it == entries_.end() ? nullptr : &*it;
}

const Stats::Entry* Stats::find(std::string_view key) const {
  return const_cast<Stats*>(this)->find(key);
}

Stats& Stats::set_value(std::string_view key, Value value) {
  if (key.empty()) throw Error("stats keys must not be empty");
  if (Entry* e = find(key)) {
    if (std::holds_alternative<Section>(e->value)) {
      throw Error(fmt::format("stats key '{}' is a section, not a value", key));
    }
    e->value = std::move(value);
  } else {
    entries_.push_back({std::string(key), std::move(value)});
  }
  return *this;
}

Stats& Stats::set(std::string_view key, double value) { return set_value(key, value); }
Stats& Stats::set(std::string_view key, std::int64_t value) { return set_value(key, value); }
Stats& Stats::set(std::string_view key, std::uint64_t value) { return set_value(key, value); }
Stats& Stats::set(std::string_view key, bool value) { return set_value(key, value); }
Stats& Stats::set(std::string_view key, std::string value) {
  return set_value(key, std::move(value));
}

Stats& Stats::section(std::string_view name) {
  if (name.empty()) throw Error("stats section names must not be empty");
  if (Entry* e = find(name)) {
    auto* child = std::get_if<Section>(&e->value);
    if (child == nullptr)
      throw Error(fmt::format("stats key '{}' is a value, not a section", name));
    return *child->stats;
  }
  entries_.push_back({std::string(name), Section()});
  return *std::get<Section>(entries_.back().value).stats;
}

bool Stats::contains(std::string_view key) const { return find(key) != nullptr; }

const Stats* Stats::find_section(std::string_view name) const {
  const Entry* e = find(name);
  if (e == nullptr) return nullptr;
  const auto* child = std::get_if<Section>(&e->value);
  return child == nullptr ? nullptr : child->stats.get();
}

double Stats::number(std::string_view key) const {
  const Entry* e = find(key);
  if (e == nullptr) throw Error(fmt::format("stats have no key '{}'", key));
  if (const auto* d = std::get_if<double>(&e->value)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&e->value)) return static_cast<double>(*i);
  if (const auto* u = std::get_if<std::uint64_t>(&e->value)) return static_cast<double>(*u);
  throw Error(fmt::format("stats key '{}' is not a number", key));
}

// ---------------------------------------------------------------------------------------------
// Output

namespace {

// 1234567 -> "1,234,567": counts of rays and triangles are unreadable otherwise.
template <typename Int>
std::string group_digits(Int value) {
  std::string digits = fmt::format("{}", value);
  const std::size_t first = digits[0] == '-' ? 1 : 0;
  for (std::size_t i = digits.size(); i > first + 3; i -= 3) digits.insert(i - 3, 1, ',');
  return digits;
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:.6g}", v);
}

}  // namespace

struct StatsAccess {
  static JsonValue json_of(const Stats& stats) {
    JsonValue out = JsonValue::make_object();
    for (const Stats::Entry& e : stats.entries_) {
      // NaN and infinity become null: "no meaningful value", unambiguously.
      out.set(e.key, std::visit(
                         [](const auto& v) {
                           if constexpr (std::is_same_v<std::decay_t<decltype(v)>, Stats::Section>)
                             return json_of(*v.stats);
                           else
                             return make_json(v);
                         },
                         e.value));
    }
    return out;
  }

  static std::size_t key_width(const Stats& stats, std::size_t indent) {
    std::size_t width = 0;
    for (const Stats::Entry& e : stats.entries_) {
      if (const auto* child = std::get_if<Stats::Section>(&e.value)) {
        width = std::max(width, key_width(*child->stats, indent + 2));
      } else {
        width = std::max(width, indent + e.key.size());
      }
    }
    return width;
  }

  static void summary(const Stats& stats, std::size_t indent, std::size_t width, std::string& out) {
    for (const Stats::Entry& e : stats.entries_) {
      const std::string pad(indent, ' ');
      if (const auto* child = std::get_if<Stats::Section>(&e.value)) {
        out += fmt::format("{}{}\n", pad, e.key);
        summary(*child->stats, indent + 2, width, out);
        continue;
      }
      const std::string value = std::visit(
          [](const auto& v) -> std::string {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, double>) {
              return format_double(v);
            } else if constexpr (std::is_same_v<T, bool>) {
              return v ? "yes" : "no";
            } else if constexpr (std::is_same_v<T, std::string>) {
              return v;
            } else if constexpr (std::is_same_v<T, Stats::Section>) {
              return {};  // Unreachable: sections are handled above.
            } else {
              return group_digits(v);
            }
          },
          e.value);
      out += fmt::format("{}{:<{}}  {}\n", pad, e.key, width - indent, value);
    }
  }
};

std::string Stats::to_json() const { return StatsAccess::json_of(*this).dump(2); }

void Stats::write_json(const std::filesystem::path& path) const {
  const std::string text = to_json() + "\n";
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) {
    throw IoError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(errno)));
  }
  file << text;
  file.close();
  if (!file) {
    throw IoError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(errno)));
  }
}

std::string Stats::summary() const {
  std::string out;
  StatsAccess::summary(*this, 0, StatsAccess::key_width(*this, 0), out);
  return out;
}

}  // namespace lmm
