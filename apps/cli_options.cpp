#include "apps/cli_options.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "core/error.h"

namespace lmm {

std::string resolution_override(const std::string& resolution) {
  // Digits only, passed on as written: the scene loader checks the range, as for a file value
  // (sscanf's %d would wrap 4294967360 to 64).
  const size_t x = resolution.find('x');
  auto digits = [](std::string_view s) {
    return !s.empty() && s.size() <= 18 &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  const std::string_view text(resolution);
  if (x == std::string::npos || !digits(text.substr(0, x)) || !digits(text.substr(x + 1)))
    throw UsageError("--res expects WIDTHxHEIGHT with positive integers, e.g. 1280x720; got '" +
                     resolution + "'");
  return "camera.resolution=[" + resolution.substr(0, x) + "," + resolution.substr(x + 1) + "]";
}

ProgressSink stderr_progress_sink() {
  return ProgressSink(
      [](std::string_view text) {
        std::fwrite(text.data(), 1, text.size(), stderr);
        std::fflush(stderr);
      },
      stderr_is_terminal() ? ProgressStyle::Redraw : ProgressStyle::Plain);
}

bool stderr_is_terminal() { return ::isatty(::fileno(stderr)) != 0; }

namespace {

CLI::Validator number_check(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        double value = 0.0;
        try {
          size_t used = 0;
          value = std::stod(text, &used);
          if (used != text.size()) return "expected a number, got '" + text + "'";
        } catch (const std::exception&) {
          return "expected a number, got '" + text + "'";
        }
        if (!std::isfinite(value)) return "must be finite, got " + text;
        if (allow_zero ? value < 0.0 : !(value > 0.0))
          return std::string(allow_zero ? "must be >= 0" : "must be > 0") + ", got " + text;
        return {};
      },
      allow_zero ? "NUMBER >= 0" : "NUMBER > 0");
}

}  // namespace

CLI::Validator positive_number() { return number_check(false); }
CLI::Validator non_negative_number() { return number_check(true); }

namespace {
std::string& stored_command_line() {
  static std::string line;
  return line;
}
}  // namespace

void remember_command_line(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789-_./=:,+@%") == std::string::npos;
    if (i > 0) line += ' ';
    if (plain) {
      line += arg;
      continue;
    }
    line += '\'';
    for (char c : arg) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  stored_command_line() = line;
}

const std::string& command_line() { return stored_command_line(); }

}  // namespace lmm
