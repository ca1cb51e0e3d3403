// `hvio compare --sweep KEY=V1,V2,...`: a run per value (with several sweeps, per combination of
// values) of every config, each its own config in the tables: `<config>@KEY=V`, with several
// sweeps `<config>@K1=V1,K2=V2` in the order the sweeps were given.
#pragma once

#include <string>
#include <vector>

namespace hvio::eval {

struct Sweep {
  std::string key;
  std::vector<std::string> values;
};

// Parses "KEY=V1,V2,...". InputError naming --sweep for a missing key, an empty value list, an
// empty value or a value given twice.
Sweep parseSweep(const std::string& text);

struct SweepPoint {
  std::string name;                    // "K1=V1,K2=V2"; empty without sweeps
  std::vector<std::string> overrides;  // "K1=V1", "K2=V2": the run's --set
};

// Every combination of one value per sweep, the last sweep varying fastest; a single point with
// no name and no override without sweeps. InputError naming --sweep for a key swept twice.
std::vector<SweepPoint> sweepPoints(const std::vector<Sweep>& sweeps);

}  // namespace hvio::eval
