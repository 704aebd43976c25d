#pragma once
// "did you mean ...": CLI11 names an unknown subcommand or flag but suggests nothing, so main()
// looks for the closest known name itself (by the scene reader's closest_match, core/json.h).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace lmm {

// " (did you mean 'render'?)" for the first word of args (argv without the program) that names
// no subcommand of `root` or no flag of the subcommand it follows; empty when every word is known
// or nothing is close.
std::string did_you_mean(const CLI::App& root, const std::vector<std::string>& args);

// "unknown command 'rendr'" when the first word of args is no flag and no subcommand of `root`
// (CLI11 says only "A subcommand is required"); empty otherwise.
std::string unknown_command(const CLI::App& root, const std::vector<std::string>& args);

}  // namespace lmm
