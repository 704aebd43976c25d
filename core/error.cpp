#include "core/error.h"

namespace lmm {

std::string SourceLocation::to_string() const {
  if (file.empty()) return {};
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

static std::string format_scene_error(const SourceLocation& where, const std::string& message) {
  const std::string place = where.to_string();
  return place.empty() ? "error: " + message : place + ": error: " + message;
}

SceneError::SceneError(SourceLocation where, const std::string& message)
    : Error(format_scene_error(where, message)), where_(std::move(where)), message_(message) {}

}  // namespace lmm
