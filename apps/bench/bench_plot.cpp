#include "apps/bench/bench_plot.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace lmm {

namespace fs = std::filesystem;

namespace {

// How running a program went: whether it started at all, and if so how it ended.
struct ProgramRun {
  bool started = false;
  int exit_status = -1;  // -1 when a signal ended it
  std::string error;     // why it did not start
};

// Runs `program argument` directly, with no shell in between: no quoting to get wrong in paths
// and nothing in --gnuplot is interpreted. Its stdin is empty and its stdout and stderr go to
// log_path.
ProgramRun run_program(const std::string& program, const std::string& argument,
                       const std::string& log_path) {
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&io, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&io, 1, 2);
  std::string program_arg = program, argument_arg = argument;  // argv wants non-const strings
  char* argv[] = {program_arg.data(), argument_arg.data(), nullptr};
  pid_t pid = 0;
  const int spawn_error = posix_spawnp(&pid, program.c_str(), &io, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&io);
  ProgramRun run;
  if (spawn_error != 0) {
    run.error = std::generic_category().message(spawn_error);
    return run;
  }
  run.started = true;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return run;
  if (WIFEXITED(status)) run.exit_status = WEXITSTATUS(status);
  return run;
}

}  // namespace

bool draw_gnuplot(const ReportOptions& o, const std::string& name, const std::string& setup,
                  const std::string& commands, std::pair<int, int> size, ReportResult& result) {
  const fs::path dir = fs::path(o.out_dir) / "plots";
  fs::create_directories(dir);
  const fs::path script = dir / (name + ".gp");
  const std::string svg = (dir / (name + ".svg")).string(), png = (dir / (name + ".png")).string();
  std::ofstream gp(script);
  gp << setup;
  gp << fmt::format("set terminal svg size {},{} dynamic font 'sans,12'\nset output '{}'\n",
                    size.first, size.second, svg)
     << commands << "\n";
  gp << fmt::format("set terminal pngcairo size {},{} font 'sans,10'\nset output '{}'\n",
                    size.first, size.second, png)
     << commands << "\nset output\n";
  gp.close();
  const std::string log = (dir / (name + ".log")).string();
  const ProgramRun run = run_program(o.gnuplot, script.string(), log);
  const bool ok = run.exit_status == 0 && fs::exists(svg) && fs::file_size(svg) > 0 &&
                  fs::exists(png) && fs::file_size(png) > 0;
  if (!ok) {
    std::string why;
    if (!run.started) {
      why = fmt::format("cannot run '{}': {}", o.gnuplot, run.error);
      fs::remove(log);  // empty: nothing ran to write it
    } else {
      why = fmt::format("'{} {}' {}, see {}", o.gnuplot, script.string(),
                        run.exit_status == 0 ? "wrote no SVG and PNG" : "failed", log);
    }
    result.warnings.push_back("plot " + name + " not drawn (" + why + "; install gnuplot-nox)");
    return false;
  }
  fs::remove(log);  // gnuplot's chatter matters only when it fails
  result.plots.push_back(svg);
  result.plots.push_back(png);
  return true;
}

namespace {

// The series as gnuplot data blocks $d<first>.. and the plot command that draws them.
std::string data_blocks(const std::vector<Series>& series, size_t first) {
  std::string text;
  for (size_t i = 0; i < series.size(); ++i) {
    text += fmt::format("$d{} << EOD\n", first + i);
    for (const auto& [x, y] : series[i].points) text += fmt::format("{:.9g} {:.9g}\n", x, y);
    text += "EOD\n";
  }
  return text;
}

std::string plot_command(const std::vector<Series>& series, size_t first) {
  std::string command = "plot ";
  for (size_t i = 0; i < series.size(); ++i)
    command += fmt::format("{}$d{} using 1:2 with {} lw 2 pt 7 title '{}'", i ? ", " : "",
                           first + i, series[i].points_only ? "points" : "linespoints",
                           series[i].title);
  return command;
}

}  // namespace

bool plot(const ReportOptions& o, const std::string& name, const std::string& xlabel,
          const std::string& ylabel, bool log_x, bool log_y, const std::vector<Series>& series,
          const std::string& extra, ReportResult& result) {
  std::string setup = data_blocks(series, 0);
  setup += "set grid\nset key top left\n";
  setup += "set xlabel '" + xlabel + "'\nset ylabel '" + ylabel + "'\n";
  if (log_x) setup += "set logscale x\n";
  if (log_y) setup += "set logscale y\n";
  setup += extra;
  return draw_gnuplot(o, name, setup, plot_command(series, 0), {720, 450}, result);
}

bool plot_panels(const ReportOptions& o, const std::string& name, const std::string& xlabel,
                 const std::vector<Panel>& panels, ReportResult& result) {
  std::string setup;
  size_t first = 0;
  std::string commands = fmt::format("set multiplot layout 1,{}\n", panels.size());
  for (const Panel& p : panels) {
    setup += data_blocks(p.series, first);
    commands += "unset arrow\nunset label\nset grid\nset key below\nset logscale xy\n";
    commands += "set xlabel '" + xlabel + "'\nset ylabel '" + p.ylabel + "'\n";
    commands += "set title '" + p.title + "'\n" + p.extra + plot_command(p.series, first) + "\n";
    first += p.series.size();
  }
  commands += "unset multiplot";
  return draw_gnuplot(o, name, setup, commands, {int(480 * panels.size()), 420}, result);
}

}  // namespace lmm
