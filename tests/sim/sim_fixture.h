// Small, fast simulator settings shared by the sim tests: a tiny image and small textures so
// that a second of data renders in a fraction of a second.
#pragma once

#include <string>
#include <vector>

#include "io/config.h"
#include "sim/simulate.h"

namespace hvio::test {

inline std::vector<std::string> smallSimOverrides() {
  return {"camera.width=80", "camera.height=50", "scene_texture.size=256"};
}

inline sim::SimParams loadScenario(const std::string& path, std::vector<std::string> overrides) {
  const Config config = Config::fromFile(path, overrides);
  sim::SimParams params = sim::loadSimParams(config.root());
  config.checkAllKeysUsed();
  return params;
}

}  // namespace hvio::test
