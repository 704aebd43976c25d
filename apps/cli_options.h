#pragma once
// Flag parsing shared by the subcommands.

#include <CLI/CLI.hpp>
#include <string>

#include "core/progress.h"

namespace lmm {

// Number checks with a plain message ("must be > 0, got -1"), unlike CLI11's ranges to DBL_MAX.
CLI::Validator positive_number();
CLI::Validator non_negative_number();

// "--res WIDTHxHEIGHT" as the -D override it stands for ("camera.resolution=[W,H]").
// Throws UsageError for anything but two positive integers.
std::string resolution_override(const std::string& resolution);

// True when stderr is an interactive terminal (isatty): the only place a redrawn progress line
// belongs.
bool stderr_is_terminal();

// Progress text to stderr, flushed at once: a redrawn line on a terminal, else plain lines (one
// per 10 % of a phase).
ProgressSink stderr_progress_sink();

// lmm's version and commit, as --version prints them and outputs record them, are in
// apps/build_info.h.

// The process's command line, kept by main() so that outputs can record how they were made:
// the arguments joined by spaces, each quoted for a POSIX shell where it needs it.
void remember_command_line(int argc, const char* const* argv);
const std::string& command_line();

}  // namespace lmm
