// Timestamps are int64 nanoseconds everywhere (t_ns); seconds appear only inside the math.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace hvio {

constexpr int64_t kNsPerSecond = 1'000'000'000;

inline double nsToSeconds(int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }

inline int64_t secondsToNs(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e9)); }

// Decimal seconds ("1403636579.763555584") to ns, digit by digit so that all 19 digits are kept
// (a double has 15-16); exponent forms go through long double. nullopt if not a number.
std::optional<int64_t> parseSecondsToNs(const std::string& text);

}  // namespace hvio
