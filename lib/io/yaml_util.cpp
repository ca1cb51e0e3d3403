#include "io/yaml_util.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace hvio {
namespace {

template <typename T>
T convertScalar(const YAML::Node& node, const std::string& key, const std::string& file,
                const char* type_name) {
  if (!node.IsScalar()) {
    throw InputError(file, yamlLine(node), key, std::string("expected a ") + type_name);
  }
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(file, yamlLine(node), key,
                     "'" + node.Scalar() + "' is not a " + std::string(type_name));
  }
}

}  // namespace

YAML::Node loadYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  // OpenCV's "%YAML:1.0" directive is not valid YAML 1.2: blank it, keeping line numbers.
  if (text.rfind("%YAML", 0) == 0) {
    const auto eol = text.find('\n');
    text.replace(0, eol == std::string::npos ? text.size() : eol, "");
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(path, e.mark.line + 1, "", "invalid YAML: " + e.msg);
  }
}

int yamlLine(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

YAML::Node requireKey(const YAML::Node& parent, const std::string& key, const std::string& file) {
  if (!parent.IsMap()) throw InputError(file, yamlLine(parent), key, "expected a map");
  YAML::Node node = parent[key];
  if (!node) throw InputError(file, yamlLine(parent), key, "missing");
  return node;
}

double yamlDouble(const YAML::Node& node, const std::string& key, const std::string& file) {
  const double v = convertScalar<double>(node, key, file, "number");
  if (!std::isfinite(v)) throw InputError(file, yamlLine(node), key, "must be finite");
  return v;
}

int yamlInt(const YAML::Node& node, const std::string& key, const std::string& file) {
  return convertScalar<int>(node, key, file, "integer");
}

std::string yamlString(const YAML::Node& node, const std::string& key, const std::string& file) {
  return convertScalar<std::string>(node, key, file, "string");
}

bool yamlBool(const YAML::Node& node, const std::string& key, const std::string& file) {
  return convertScalar<bool>(node, key, file, "boolean (true/false)");
}

std::vector<double> yamlDoubles(const YAML::Node& node, const std::string& key,
                                const std::string& file, size_t expected_size) {
  if (!node.IsSequence()) throw InputError(file, yamlLine(node), key, "expected a list");
  if (expected_size > 0 && node.size() != expected_size) {
    throw InputError(file, yamlLine(node), key,
                     "expected " + std::to_string(expected_size) + " values, found " +
                         std::to_string(node.size()));
  }
  std::vector<double> values;
  for (const auto& item : node) values.push_back(yamlDouble(item, key, file));
  return values;
}

}  // namespace hvio
