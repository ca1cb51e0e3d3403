// Small, fast simulator settings shared by the sim tests: a tiny image and small textures so
// that a second of data renders in a fraction of a second.
#pragma once

#include <string>
#include <vector>

#include "sim_dataset.h"

namespace hvio::test {

inline std::vector<std::string> smallSimOverrides() {
  return {"camera.width=80", "camera.height=50", "scene_texture.size=256"};
}

}  // namespace hvio::test
