#pragma once
// Each subcommand of the lmm binary lives in its own file and registers itself on the root app.
// Callbacks throw lmm::Error (or CLI11's errors); main() alone prints and chooses the exit code.

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace lmm {

// A command that ran to the end but whose verdict is "no" (compare --fail-above): main() prints
// the message and exits with kVerdictExitStatus, which scripts tell apart from errors (1) and
// usage errors (2).
class NegativeVerdict : public std::runtime_error {
 public:
  explicit NegativeVerdict(const std::string& message) : std::runtime_error(message) {}
};
inline constexpr int kVerdictExitStatus = 3;

CLI::App* add_render_command(CLI::App& root);
CLI::App* add_compare_command(CLI::App& root);
CLI::App* add_generate_command(CLI::App& root);
CLI::App* add_embree_limit_command(CLI::App& root);
CLI::App* add_figures_command(CLI::App& root);
CLI::App* add_bench_command(CLI::App& root);
CLI::App* add_report_command(CLI::App& root);
CLI::App* add_scene_command(CLI::App& root);
CLI::App* add_merge_command(CLI::App& root);

}  // namespace lmm
