#pragma once
// Flag parsing shared by the subcommands.

#include <string>

namespace lmm {

// "--res WIDTHxHEIGHT" as the -D override it stands for ("camera.resolution=[W,H]").
// Throws UsageError for anything but two positive integers.
std::string resolution_override(const std::string& resolution);

}  // namespace lmm
