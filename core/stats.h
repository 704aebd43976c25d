#pragma once
// Run statistics in insertion order, with nested sections: what --stats-json writes and what
// the end-of-render summary prints.
//
//   Stats stats;
//   stats.set("scene", "cornell").set("triangles", 1234);
//   stats.section("phases").set("render_s", 1.2);

#include <chrono>
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace lmm {

class Stats {
 public:
  // Setting an existing key replaces its value and keeps its position. Throws lmm::Error when
  // key is empty or names a section.
  Stats& set(std::string_view key, double value);
  Stats& set(std::string_view key, std::int64_t value);
  Stats& set(std::string_view key, std::uint64_t value);
  Stats& set(std::string_view key, bool value);
  Stats& set(std::string_view key, std::string value);
  Stats& set(std::string_view key, const char* value) { return set(key, std::string(value)); }
  // Any other integer type (int, long, size_t, ...), which would otherwise be ambiguous.
  template <std::integral T>
  requires(!std::same_as<T, bool>) Stats& set(std::string_view key, T value) {
    if constexpr (std::is_signed_v<T>) {
      return set(key, static_cast<std::int64_t>(value));
    } else {
      return set(key, static_cast<std::uint64_t>(value));
    }
  }

  // The nested section called name, created (at the end) on first use. The reference stays
  // valid as long as this Stats does. Throws lmm::Error when name holds a value.
  Stats& section(std::string_view name);

  bool contains(std::string_view key) const;
  // nullptr when absent or not a section.
  const Stats* find_section(std::string_view name) const;
  // A number entry as double. Throws lmm::Error when key is absent or not a number.
  double number(std::string_view key) const;
  bool empty() const { return entries_.empty(); }
  std::size_t size() const { return entries_.size(); }

  // Pretty JSON (2-space indent), keys in insertion order. Non-finite numbers become null.
  std::string to_json() const;
  // Writes to_json() plus a newline. Throws lmm::IoError.
  void write_json(const std::filesystem::path& path) const;
  // Aligned "key  value" lines, sections as indented blocks, for humans.
  std::string summary() const;

 private:
  // A nested Stats behind a pointer (the type is incomplete here, and references handed out by
  // section() must survive entries_ growing) that still copies deeply.
  struct Section {
    std::unique_ptr<Stats> stats;
    Section();
    Section(const Section& other);
    Section& operator=(const Section& other);
    Section(Section&&) noexcept;
    Section& operator=(Section&&) noexcept;
    ~Section();
  };
  using Value = std::variant<double, std::int64_t, std::uint64_t, bool, std::string, Section>;
  struct Entry {
    std::string key;
    Value value;
  };

  Entry* find(std::string_view key);
  const Entry* find(std::string_view key) const;
  Stats& set_value(std::string_view key, Value value);
  friend struct StatsAccess;  // The .cpp's JSON and summary writers walk entries_.

  std::vector<Entry> entries_;
};

// Wall-clock stopwatch on steady_clock, started on construction.
class Timer {
 public:
  Timer() : start_(std::chrono::steady_clock::now()) {}
  void reset() { start_ = std::chrono::steady_clock::now(); }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  // For integer counters, whose sums over threads do not depend on the order of addition.
  std::int64_t nanoseconds() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() -
                                                                start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace lmm
