#pragma once
// "did you mean ...": CLI11 names an unknown subcommand or flag but suggests nothing, so main()
// looks for the closest known name itself.

#include <CLI/CLI.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace lmm {

// Levenshtein distance (insertions, deletions, substitutions).
size_t edit_distance(std::string_view a, std::string_view b);

// The closest of `names` to `word`, if it is close enough to be a likely typo (at most a third
// of the word's letters off, and at most 3); empty otherwise.
std::string closest_name(std::string_view word, const std::vector<std::string>& names);

// " (did you mean 'render'?)" for the first word of args (argv without the program) that names
// no subcommand of `root` or no flag of the subcommand it follows; empty when every word is known
// or nothing is close.
std::string did_you_mean(const CLI::App& root, const std::vector<std::string>& args);

}  // namespace lmm
