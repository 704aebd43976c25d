#pragma once
// Helpers shared by the scene tests: temporary directories, scene text builders, and checks that
// an error names the right text at the right line and column.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "core/scene_loader.h"

namespace lmm::test {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("lmm_test_" + std::string(info->test_suite_name()) + "_" +
                                         info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string dir() const { return path_.string(); }
  std::string path(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& data) const {
    std::ofstream(path_ / name, std::ios::binary) << data;
    return path(name);
  }

 private:
  fs::path path_;
};

// Line 1 holds the format and camera; `members` start on line 2, column 1.
inline std::string scene_with(const std::string& members) {
  return "{\"format\": 1, \"camera\": {\"eye\": [0, 0, -5], \"look_at\": [0, 0, 0]},\n" + members +
         "\n}";
}

inline const std::string kWhite = R"("materials": {"white": {}, "glass": {"kt": 0.5}},)";

inline Scene parse(const std::string& text, const std::string& base_dir = ".",
                   const SceneLoadOptions& options = {}) {
  return parse_scene(text, "test.json", base_dir, options);
}

// The line and column of the first occurrence of `marker` in `text`: where an error must point.
inline std::pair<int, int> locate(const std::string& text, const std::string& marker) {
  const size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << "marker " << marker << " not in\n" << text;
  if (at == std::string::npos) return {0, 0};
  const size_t line_start =
      text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
  const int line =
      1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  return {line, static_cast<int>(at - line_start) + 1};
}

// Parsing `text` must fail with a message containing `message`, located at `marker`.
inline void expect_error(const std::string& text, const std::string& message,
                         const std::string& marker, const std::string& base_dir = ".",
                         const SceneLoadOptions& options = {}) {
  const auto [line, column] = locate(text, marker);
  try {
    parse(text, base_dir, options);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const SceneError& e) {
    EXPECT_NE(e.message().find(message), std::string::npos)
        << "message: " << e.message() << "\nwanted: " << message;
    EXPECT_EQ(e.where().line, line) << e.what() << "\nwanted at: " << marker;
    EXPECT_EQ(e.where().column, column) << e.what() << "\nwanted at: " << marker;
  }
}

// One shape on line 3 of a scene with materials "white" and "glass".
inline std::string one_shape(const std::string& shape) {
  return scene_with(kWhite + "\n\"shapes\": [" + shape + "]");
}

// Load options that collect every warning as "file:line:col: message" into `warnings`.
inline SceneLoadOptions collecting_warnings(std::vector<std::string>& warnings) {
  SceneLoadOptions options;
  options.on_warning = [&warnings](const SourceLocation& where, const std::string& message) {
    warnings.push_back(where.to_string() + ": " + message);
  };
  return options;
}

// A unit square of two triangles plus one zero-area triangle, as ascii PLY.
inline std::string small_ply() {
  std::string s =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n3 0 1 1\n";
  return s;
}

}  // namespace lmm::test
