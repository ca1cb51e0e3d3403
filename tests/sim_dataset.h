// Simulated datasets for the tests that run the estimator (or a part of it) on simulated
// flights.
#pragma once

#include <string>
#include <vector>

#include "io/config.h"
#include "sim/simulate.h"

namespace hvio::test {

// Writes the ASL dataset of the scenario file with the overrides into dir and returns its
// parameters. The images come from the reference renderer (render.albedo_cache_mb=0), as those
// of the README's results: these tests' bounds were set on its images. The default albedo cache
// draws slightly less fine detail, and on three of these flights that moves a marginal case
// across a bound (lib/sim/README.md, Albedo cache).
inline sim::SimParams simulateReference(const std::string& scenario,
                                        std::vector<std::string> overrides,
                                        const std::string& dir) {
  overrides.push_back("render.albedo_cache_mb=0");
  const Config cfg = Config::fromFile(scenario, overrides);
  const sim::SimParams params = sim::loadSimParams(cfg.root());
  cfg.checkAllKeysUsed();
  sim::simulate(params, dir);
  return params;
}

}  // namespace hvio::test
