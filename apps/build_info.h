#pragma once
// What built this binary, for outputs that must say where their numbers came from (EXR headers,
// bench files): lmm's version, the source commit at build time, the build type, the compiler and
// the flags every lmm target was compiled with.

#include <string>

namespace lmm {

struct BuildInfo {
  std::string version;     // "lmm 0.1.0"
  std::string commit;      // git hash, "-dirty" with uncommitted changes; "unknown" outside git
  std::string build_type;  // Release, Debug, ...
  std::string compiler;    // "GNU 12.2.0"
  std::string flags;       // lmm's own compile options for this build type
};

const BuildInfo& build_info();

}  // namespace lmm
