// Config YAML with `base:`: the input is c.yaml beside a valid base.yaml (so `base: base.yaml`
// resolves); the first byte picks `hvio run`'s estimator config or `hvio simulate`'s scenario,
// read with every key checked as the commands do.
#include "core/error.h"
#include "estimator/estimator_params.h"
#include "fuzz_input.h"
#include "io/config.h"
#include "sim/simulate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const bool base_written = [] {
    const std::string base =
        "estimator:\n  init: {method: pnp, start_height_m: 0.5}\n"
        "scene: asphalt\ncamera: {width: 80, height: 50}\n";
    hvio::fuzz::inputFile("base.yaml", reinterpret_cast<const uint8_t*>(base.data()), base.size());
    return true;
  }();
  (void)base_written;
  const std::string path = hvio::fuzz::inputFile("c.yaml", data + 1, size - 1).string();
  try {
    if (data[0] % 2 == 0) {
      const hvio::Config config = hvio::Config::fromFile(path);
      hvio::estimator::loadEstimatorParams(config);
      config.checkAllKeysUsed();
    } else {
      hvio::sim::loadScenario(path, {});
    }
  } catch (const hvio::InputError&) {
  }
  return 0;
}
