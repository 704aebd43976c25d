#pragma once
// Errors thrown by lmm libraries. Only apps/ print them and exit the process.

#include <stdexcept>
#include <string>

namespace lmm {

// Where a piece of scene input came from. line and column are 1-based; 0 means unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  bool known() const { return !file.empty(); }
  // "file:line:col", "file" when line is unknown, "" when nothing is known.
  std::string to_string() const;
};

// Base class of every error lmm throws on purpose.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Bad scene or model input. what() reads "file:line:col: error: message" when the place is known.
class SceneError : public Error {
 public:
  SceneError(SourceLocation where, const std::string& message);
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// Bad command-line or option values (not tied to a file).
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& message) : Error(message) {}
};

// A file that cannot be read or written.
class IoError : public Error {
 public:
  explicit IoError(const std::string& message) : Error(message) {}
};

}  // namespace lmm
