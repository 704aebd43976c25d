// The lmm command line: render, scene, compare, generate, embree-limit, figures, bench, report.
// Libraries throw; this file alone prints errors and chooses the exit code.

#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "apps/build_info.h"
#include "apps/cli_options.h"
#include "apps/cli_suggestions.h"
#include "apps/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  CLI::App app{
      "lmm: Whitted ray tracing (RRTA) and the light meshes method (LMM) for scenes with "
      "semitransparent surfaces"};
  app.require_subcommand(1);
  app.set_version_flag("--version", lmm::build_info().version + " (commit " +
                                        lmm::build_info().commit + ")");
  lmm::remember_command_line(argc, argv);
  lmm::add_render_command(app);
  lmm::add_compare_command(app);
  lmm::add_generate_command(app);
  lmm::add_embree_limit_command(app);
  lmm::add_figures_command(app);
  lmm::add_bench_command(app);
  lmm::add_report_command(app);
  lmm::add_scene_command(app);
  lmm::add_merge_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print through CLI11; a usage error is one line, like every other.
    if (e.get_exit_code() == 0) return app.exit(e);
    // CLI11 suggests nothing: the closest subcommand or flag to a misspelt one is ours to find.
    const std::vector<std::string> args(argv + 1, argv + argc);
    const std::string unknown = lmm::unknown_command(app, args);
    std::fprintf(stderr, "lmm: error: %s%s (see --help)\n",
                 unknown.empty() ? e.what() : unknown.c_str(),
                 lmm::did_you_mean(app, args).c_str());
    return 2;
  } catch (const lmm::NegativeVerdict& e) {
    std::fprintf(stderr, "lmm: %s\n", e.what());
    return lmm::kVerdictExitStatus;
  } catch (const lmm::Error& e) {
    std::fprintf(stderr, "lmm: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "lmm: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lmm: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
