// Simulated datasets for the tests that run the estimator (or a part of it) on simulated
// flights.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "sim/simulate.h"

namespace hvio::test {

enum class Renderer {
  kReference,    // `hvio simulate`'s default: the scene's albedo at every sample
  kAlbedoCache,  // render.albedo_cache_mb=256: the faster cache with its wider filter
};

// Writes the ASL dataset of the scenario file with the overrides into dir and returns its
// parameters. The tests that run the estimator on simulated flights use the default reference
// renderer, as docs/results.md's datasets and `hvio simulate` do: their bounds were set on its
// images. With the albedo cache (slightly less fine detail) three of their cases cross a bound,
// each said where it is asserted (lib/sim/README.md, Albedo cache).
inline sim::SimParams simulateDataset(const std::string& scenario,
                                      std::vector<std::string> overrides, const std::string& dir,
                                      Renderer renderer = Renderer::kReference) {
  for (const std::string& o : overrides) {
    if (o.rfind("render.albedo_cache_mb=", 0) == 0) {
      throw std::invalid_argument("the renderer is simulateDataset's argument, not " + o);
    }
  }
  if (renderer == Renderer::kAlbedoCache) overrides.push_back("render.albedo_cache_mb=256");
  const sim::SimParams params = sim::loadScenario(scenario, overrides);
  sim::simulate(params, dir);
  return params;
}

}  // namespace hvio::test
