#pragma once
// How much of the machine other processes used while a timing ran, from /proc: the busy time of
// all CPUs (/proc/stat, steal included: a hypervisor's other guests) minus this process's own
// (/proc/self/stat utime + stime; its children are others), as a fraction of the elapsed time
// times the CPU count. A timing taken while others used more than a few per cent is suspect.

#include <chrono>
#include <cstdint>

namespace lmm {

class MachineLoadMeter {
 public:
  MachineLoadMeter();  // starts measuring
  // The fraction of the machine others used since construction, in [0, 1]; 0 where /proc is
  // missing (the timing is then taken as undisturbed).
  double others_fraction() const;

 private:
  uint64_t busy_ticks_ = 0, own_ticks_ = 0;
  std::chrono::steady_clock::time_point start_;
  bool available_ = false;
};

// A timing is repeated while others used more than this fraction of the machine (bounded by
// kMaxDisturbedReruns per timing).
inline constexpr double kDisturbanceLimit = 0.05;
inline constexpr int kMaxDisturbedReruns = 2;

}  // namespace lmm
