#pragma once
// Each subcommand of the lmm binary lives in its own file and registers itself on the root app.
// Callbacks throw lmm::Error (or CLI11's errors); main() alone prints and chooses the exit code.

#include <CLI/CLI.hpp>

namespace lmm {

CLI::App* add_render_command(CLI::App& root);
CLI::App* add_compare_command(CLI::App& root);
CLI::App* add_generate_command(CLI::App& root);
CLI::App* add_embree_limit_command(CLI::App& root);
CLI::App* add_figures_command(CLI::App& root);
CLI::App* add_bench_command(CLI::App& root);
CLI::App* add_report_command(CLI::App& root);

}  // namespace lmm
