// Timestamps are int64 nanoseconds everywhere (t_ns); seconds appear only inside the math.
#pragma once

#include <cmath>
#include <cstdint>

namespace hvio {

constexpr int64_t kNsPerSecond = 1'000'000'000;

inline double nsToSeconds(int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }

inline int64_t secondsToNs(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e9)); }

}  // namespace hvio
