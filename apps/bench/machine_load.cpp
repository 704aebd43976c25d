#include "apps/bench/machine_load.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace lmm {
namespace {

// All CPUs' busy ticks: user, nice, system, irq, softirq, steal (not idle, not iowait).
bool read_busy_ticks(uint64_t& busy) {
  std::ifstream in("/proc/stat");
  std::string cpu;
  uint64_t user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
  if (!(in >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq) || cpu != "cpu")
    return false;
  in >> steal;  // absent on old kernels
  busy = user + nice + system + irq + softirq + steal;
  return true;
}

// This process's user + system ticks: fields 14 and 15 of /proc/self/stat, counted after the
// command name's closing parenthesis (the name may hold spaces).
bool read_own_ticks(uint64_t& own) {
  std::ifstream in("/proc/self/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t close = text.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream fields(text.substr(close + 2));
  std::string skip;
  for (int field = 3; field < 14; ++field) fields >> skip;
  uint64_t utime = 0, stime = 0;
  if (!(fields >> utime >> stime)) return false;
  own = utime + stime;
  return true;
}

}  // namespace

MachineLoadMeter::MachineLoadMeter() : start_(std::chrono::steady_clock::now()) {
  available_ = read_busy_ticks(busy_ticks_) && read_own_ticks(own_ticks_);
}

double MachineLoadMeter::others_fraction() const {
  uint64_t busy = 0, own = 0;
  if (!available_ || !read_busy_ticks(busy) || !read_own_ticks(own)) return 0.0;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double ticks_per_second = double(sysconf(_SC_CLK_TCK));
  const double cpus = double(std::max(1u, std::thread::hardware_concurrency()));
  if (!(elapsed > 0.0) || !(ticks_per_second > 0.0)) return 0.0;
  // Both counters tick at 1/HZ and are read twice each: two ticks of others are quantisation,
  // which would otherwise flag every timing under a second or so as disturbed.
  const double others =
      std::max(0.0, double(int64_t(busy - busy_ticks_) - int64_t(own - own_ticks_)) - 2.0);
  return std::clamp(others / (ticks_per_second * elapsed * cpus), 0.0, 1.0);
}

}  // namespace lmm
