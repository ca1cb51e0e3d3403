#include "io/config.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "io/yaml_util.h"

namespace hvio {
namespace fs = std::filesystem;

// Where a key's value came from: a file and its line, or "--set key=value" with line 0.
struct KeyOrigin {
  std::string source;
  int line = 0;
};

struct Config::State {
  std::map<std::string, KeyOrigin> origin;  // dotted key -> what set it last
  std::set<std::string> used;
};

namespace {

constexpr int kMaxBaseDepth = 16;

std::string joinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// Records `source` as the origin of every leaf below node; InputError for a key that is not a
// name (YAML allows a list or a map as a key: `? [a, b]`), which no config has.
void recordOrigins(const YAML::Node& node, const std::string& prefix, const std::string& source,
                   std::map<std::string, KeyOrigin>* origin) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        throw InputError(source, yamlLine(kv.first), prefix,
                         "a key must be a name, not a list or a map");
      }
      recordOrigins(kv.second, joinKey(prefix, kv.first.as<std::string>()), source, origin);
    }
  } else {
    const bool from_file = source.rfind("--set", 0) != 0;
    (*origin)[prefix] = {source, from_file ? yamlLine(node) : 0};
  }
}

// Deep-merges overlay into base (maps merge key by key; anything else replaces). Nodes are
// shared, not cloned, so that they keep their line numbers for error messages.
YAML::Node merge(const YAML::Node& base, const YAML::Node& overlay) {
  if (!base.IsMap() || !overlay.IsMap()) return overlay;
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : base) out[kv.first.as<std::string>()] = kv.second;
  for (const auto& kv : overlay) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node existing = base[key];
    out[key] = existing ? merge(existing, kv.second) : kv.second;
  }
  return out;
}

YAML::Node loadLayered(const std::string& path, int depth,
                       std::map<std::string, KeyOrigin>* origin) {
  if (depth > kMaxBaseDepth) throw InputError(path, 0, "base", "too many nested base files");
  YAML::Node node = loadYamlFile(path);
  if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) throw InputError(path, yamlLine(node), "", "a config must be a YAML map");
  YAML::Node base_tree(YAML::NodeType::Map);
  if (const YAML::Node base = node["base"]) {
    const std::string base_name = yamlString(base, "base", path);
    const fs::path base_path = fs::path(path).parent_path() / base_name;
    // The error_code form: a name the file system refuses (too long, say) is bad input too.
    std::error_code error;
    if (!fs::is_regular_file(base_path, error)) {
      const bool exists = !error && fs::exists(base_path, error);
      throw InputError(
          path, yamlLine(base), "base",
          "file '" + base_path.string() + "' " +
              (error ? error.message() : std::string(exists ? "is not a file" : "not found")));
    }
    base_tree = loadLayered(base_path.string(), depth + 1, origin);
    node.remove("base");
  }
  recordOrigins(node, "", path, origin);
  return merge(base_tree, node);
}

void applyOverride(const std::string& assignment, YAML::Node* tree,
                   std::map<std::string, KeyOrigin>* origin) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set", 0, assignment, "expected key=value");
  }
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::ParserException& e) {
    throw InputError("--set", 0, key, "invalid value: " + e.msg);
  }
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node node = *tree;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    if (parts[i].empty()) throw InputError("--set", 0, key, "empty key component");
    if (node[parts[i]] && !node[parts[i]].IsMap()) {
      throw InputError("--set", 0, key, "'" + parts[i] + "' is a value, not a section");
    }
    if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[parts[i]]);
  }
  node[parts.back()] = value;
  recordOrigins(value, key, "--set " + assignment, origin);
}

void collectUnused(const YAML::Node& node, const std::string& prefix,
                   const std::set<std::string>& used, std::vector<std::string>* unused) {
  if (node.IsMap()) {  // an empty section has no keys to report
    for (const auto& kv : node) {
      collectUnused(kv.second, joinKey(prefix, kv.first.as<std::string>()), used, unused);
    }
  } else if (!used.count(prefix)) {
    unused->push_back(prefix);
  }
}

}  // namespace

Config::Config(const YAML::Node& tree, std::shared_ptr<State> state)
    : tree_(tree), state_(std::move(state)) {}

Config Config::fromFile(const std::string& path, const std::vector<std::string>& overrides) {
  auto state = std::make_shared<State>();
  YAML::Node tree = loadLayered(path, 0, &state->origin);
  for (const std::string& o : overrides) applyOverride(o, &tree, &state->origin);
  return Config(tree, state);
}

Config Config::fromString(const std::string& yaml, const std::string& source_name,
                          const std::vector<std::string>& overrides) {
  auto state = std::make_shared<State>();
  YAML::Node tree;
  try {
    tree = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw InputError(source_name, e.mark.line + 1, "", "invalid YAML: " + e.msg);
  }
  if (tree.IsNull()) tree = YAML::Node(YAML::NodeType::Map);
  if (!tree.IsMap()) throw InputError(source_name, 0, "", "a config must be a YAML map");
  recordOrigins(tree, "", source_name, &state->origin);
  for (const std::string& o : overrides) applyOverride(o, &tree, &state->origin);
  return Config(tree, state);
}

ConfigSection Config::root() const { return ConfigSection(tree_, "", state_); }

ConfigSection Config::section(const std::string& dotted_path) const {
  ConfigSection s = root();
  size_t start = 0;
  while (start <= dotted_path.size() && !dotted_path.empty()) {
    const auto dot = dotted_path.find('.', start);
    s = s.child(dotted_path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return s;
}

void Config::checkAllKeysUsed() const {
  std::vector<std::string> unused;
  collectUnused(tree_, "", state_->used, &unused);
  if (unused.empty()) return;
  const std::string& key = unused.front();
  const auto it = state_->origin.find(key);
  std::string others;
  for (size_t i = 1; i < unused.size(); ++i) others += (i > 1 ? ", " : "") + unused[i];
  const KeyOrigin where = it == state_->origin.end() ? KeyOrigin{"config", 0} : it->second;
  throw InputError(where.source, where.line, key,
                   "unknown key" + (others.empty() ? "" : " (also unknown: " + others + ")"));
}

std::string Config::dump() const {
  YAML::Emitter out;
  out << tree_;
  return out.c_str();
}

ConfigSection::ConfigSection(const YAML::Node& node, std::string path,
                             std::shared_ptr<Config::State> state)
    : node_(node), path_(std::move(path)), state_(std::move(state)) {}

ConfigSection& ConfigSection::operator=(const ConfigSection& other) {
  if (this == &other) return *this;
  node_.reset(other.node_);  // YAML::Node's own operator= would overwrite the shared tree
  path_ = other.path_;
  state_ = other.state_;
  return *this;
}

std::string ConfigSection::keyPath(const std::string& key) const { return joinKey(path_, key); }

InputError ConfigSection::error(const std::string& key, const std::string& what) const {
  const std::string full = keyPath(key);
  const auto it = state_->origin.find(full);
  if (it != state_->origin.end()) return InputError(it->second.source, it->second.line, full, what);
  const YAML::Node node = lookup(key);
  return InputError("config", node ? yamlLine(node) : 0, full, what);
}

YAML::Node ConfigSection::lookup(const std::string& key) const {
  if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& map = node_;  // const access: a missing key must not be inserted
  return map[key];
}

bool ConfigSection::has(const std::string& key) const { return static_cast<bool>(lookup(key)); }

ConfigSection ConfigSection::child(const std::string& key) const {
  const YAML::Node node = lookup(key);
  if (node && !node.IsMap()) throw error(key, "expected a section (a map of keys)");
  return ConfigSection(node ? node : YAML::Node(YAML::NodeType::Undefined), keyPath(key), state_);
}

namespace {

template <typename T>
bool readScalar(const ConfigSection& section, const YAML::Node& node, const std::string& key,
                const char* type_name, T* value) {
  if (!node) return false;
  if (!node.IsScalar()) throw section.error(key, std::string("expected a ") + type_name);
  try {
    *value = node.as<T>();
  } catch (const YAML::Exception&) {
    throw section.error(key, "'" + node.Scalar() + "' is not a " + type_name);
  }
  return true;
}

}  // namespace

void ConfigSection::get(const std::string& key, double* value) const {
  if (readScalar(*this, lookup(key), key, "number", value)) {
    state_->used.insert(keyPath(key));
    if (!std::isfinite(*value)) throw error(key, "must be finite");
  }
}

void ConfigSection::get(const std::string& key, int* value) const {
  if (readScalar(*this, lookup(key), key, "integer", value)) state_->used.insert(keyPath(key));
}

void ConfigSection::get(const std::string& key, bool* value) const {
  if (readScalar(*this, lookup(key), key, "boolean (true/false)", value)) {
    state_->used.insert(keyPath(key));
  }
}

void ConfigSection::get(const std::string& key, std::string* value) const {
  if (readScalar(*this, lookup(key), key, "string", value)) state_->used.insert(keyPath(key));
}

void ConfigSection::get(const std::string& key, std::vector<double>* value) const {
  const YAML::Node node = lookup(key);
  if (!node) return;
  if (!node.IsSequence()) throw error(key, "expected a list of numbers");
  std::vector<double> out;
  for (const auto& item : node) {
    try {
      out.push_back(item.as<double>());
    } catch (const YAML::Exception&) {
      throw error(key, "'" + item.Scalar() + "' is not a number");
    }
  }
  *value = out;
  state_->used.insert(keyPath(key));
}

}  // namespace hvio
