#include "eval/run_info.h"

#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "io/yaml_util.h"

namespace hvio::eval {
namespace {

bool present(const YAML::Node& parent, const char* key) {
  return parent.IsMap() && parent[key] && !parent[key].IsNull();
}

template <typename T>
std::optional<T> optionalField(const YAML::Node& parent, const char* key, const std::string& path,
                               const std::string& prefix) {
  if (!present(parent, key)) return std::nullopt;
  try {
    return parent[key].as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(path, yamlLine(parent[key]), prefix + key, "has the wrong type");
  }
}

}  // namespace

RunInfo readRunJson(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  if (!root.IsMap()) throw InputError(path, 1, "", "run.json is not a JSON object");
  RunInfo info;
  info.path = path;
  info.real_time_factor = optionalField<double>(root, "real_time_factor", path, "");
  if (!present(root, "init")) return info;
  const YAML::Node init = root["init"];
  info.init_method = optionalField<std::string>(init, "method", path, "init.");
  info.init_success = optionalField<bool>(init, "success", path, "init.");
  info.init_t_ns = optionalField<int64_t>(init, "t_ns", path, "init.");
  info.window_t_start_ns = optionalField<int64_t>(init, "window_t_start_ns", path, "init.");
  info.window_t_end_ns = optionalField<int64_t>(init, "window_t_end_ns", path, "init.");
  if (present(init, "homography_indicator")) {
    info.homography_indicator =
        optionalField<std::vector<double>>(init, "homography_indicator", path, "init.")
            .value_or(std::vector<double>{});
  }
  return info;
}

}  // namespace hvio::eval
