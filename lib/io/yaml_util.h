// yaml-cpp helpers that turn every parse or type problem into an InputError naming the file,
// the line and the key.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace hvio {

// Loads a YAML file. Accepts the OpenCV-style "%YAML:1.0" first line of EuRoC sensor.yaml files.
YAML::Node loadYamlFile(const std::string& path);

// 1-based line of a node in its file (0 if unknown).
int yamlLine(const YAML::Node& node);

// A required key of map `parent`; throws InputError(file, line, key, "missing") if absent.
YAML::Node requireKey(const YAML::Node& parent, const std::string& key, const std::string& file);

// Scalar conversions that throw InputError naming the key on a type mismatch.
double yamlDouble(const YAML::Node& node, const std::string& key, const std::string& file);
int yamlInt(const YAML::Node& node, const std::string& key, const std::string& file);
std::string yamlString(const YAML::Node& node, const std::string& key, const std::string& file);
bool yamlBool(const YAML::Node& node, const std::string& key, const std::string& file);
std::vector<double> yamlDoubles(const YAML::Node& node, const std::string& key,
                                const std::string& file, size_t expected_size);

}  // namespace hvio
