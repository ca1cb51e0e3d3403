#include "eval/sweep.h"

#include <algorithm>

#include "core/error.h"

namespace hvio::eval {

Sweep parseSweep(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--sweep", 0, text, "expected KEY=V1,V2,...");
  }
  Sweep sweep;
  sweep.key = text.substr(0, eq);
  const std::string list = text.substr(eq + 1);
  if (list.empty()) throw InputError("--sweep", 0, sweep.key, "empty value list");
  for (size_t start = 0; start <= list.size();) {
    const size_t comma = std::min(list.find(',', start), list.size());
    const std::string value = list.substr(start, comma - start);
    if (value.empty()) throw InputError("--sweep", 0, sweep.key, "empty value in '" + list + "'");
    if (std::find(sweep.values.begin(), sweep.values.end(), value) != sweep.values.end()) {
      throw InputError("--sweep", 0, sweep.key, "value '" + value + "' given twice");
    }
    sweep.values.push_back(value);
    start = comma + 1;
  }
  return sweep;
}

std::vector<SweepPoint> sweepPoints(const std::vector<Sweep>& sweeps) {
  std::vector<SweepPoint> points(1);
  for (size_t s = 0; s < sweeps.size(); ++s) {
    for (size_t t = 0; t < s; ++t) {
      if (sweeps[t].key == sweeps[s].key) {
        throw InputError("--sweep", 0, sweeps[s].key, "key swept twice");
      }
    }
    std::vector<SweepPoint> product;
    for (const SweepPoint& p : points) {
      for (const std::string& v : sweeps[s].values) {
        SweepPoint q = p;
        const std::string assignment = sweeps[s].key + "=" + v;
        q.name += (q.name.empty() ? "" : ",") + assignment;
        q.overrides.push_back(assignment);
        product.push_back(q);
      }
    }
    points = product;
  }
  return points;
}

}  // namespace hvio::eval
