#include "core/time.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>

namespace hvio {

std::optional<int64_t> parseSecondsToNs(const std::string& text) {
  if (text.find_first_of("eE") != std::string::npos) {
    char* end = nullptr;
    const long double d = std::strtold(text.c_str(), &end);
    if (end != text.c_str() + text.size() || !std::isfinite(static_cast<double>(d)) ||
        std::abs(d) > 9.2e9L) {
      return std::nullopt;
    }
    return static_cast<int64_t>(std::llround(static_cast<double>(d * 1e9L)));
  }
  // Digits only, so a 19-digit seconds.nanoseconds value keeps every digit (a double has 15-16).
  size_t i = 0;
  const bool negative = !text.empty() && text[0] == '-';
  if (negative || (!text.empty() && text[0] == '+')) i = 1;
  int64_t whole = 0;
  int64_t frac_ns = 0;
  int whole_digits = 0;
  int frac_digits = 0;
  bool round_up = false;
  for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]));
       ++i, ++whole_digits) {
    if (whole_digits >= 10) return std::nullopt;
    whole = whole * 10 + (text[i] - '0');
  }
  if (i < text.size() && text[i] == '.') {
    for (++i; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) {
      if (frac_digits < 9) {
        frac_ns = frac_ns * 10 + (text[i] - '0');
      } else if (frac_digits == 9) {
        round_up = text[i] >= '5';
      }
      ++frac_digits;
    }
  }
  if (i != text.size() || whole_digits + frac_digits == 0) return std::nullopt;
  for (int d = std::min(frac_digits, 9); d < 9; ++d) frac_ns *= 10;
  // int64 ns end in year 2262: reject what does not fit instead of overflowing.
  constexpr int64_t kMaxWholeSeconds = (INT64_MAX - kNsPerSecond) / kNsPerSecond;
  if (whole > kMaxWholeSeconds) return std::nullopt;
  const int64_t ns = whole * kNsPerSecond + frac_ns + (round_up ? 1 : 0);
  return negative ? -ns : ns;
}

}  // namespace hvio
