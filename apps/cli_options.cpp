#include "apps/cli_options.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/error.h"

namespace lmm {

std::string resolution_override(const std::string& resolution) {
  int w = 0, h = 0;
  char extra = 0;
  if (std::sscanf(resolution.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w <= 0 || h <= 0)
    throw UsageError("--res expects WIDTHxHEIGHT with positive integers, e.g. 1280x720; got '" +
                     resolution + "'");
  return "camera.resolution=[" + std::to_string(w) + "," + std::to_string(h) + "]";
}

ProgressSink stderr_progress_sink() {
  return [](std::string_view text) {
    std::fwrite(text.data(), 1, text.size(), stderr);
    std::fflush(stderr);
  };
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

}  // namespace lmm
