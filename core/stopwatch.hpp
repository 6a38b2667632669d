// Elapsed wall time for the per-stage timings that runs report (simulation, training, the CLI's
// stage tables), on the steady clock so that a clock adjustment never gives a negative stage.
#pragma once

#include <chrono>

namespace radar4d {

// Seconds from `start` to now.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace radar4d
