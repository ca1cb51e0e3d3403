// Layered YAML configuration: a file, the files it names with `base:` (resolved relative to
// it, deep-merged underneath), then `--set a.b.c=value` overrides. The config remembers every
// key a module reads, so that checkAllKeysUsed() reports a misspelt or unsupported key with
// the file and line that set it. No global state: each module reads its own section into its
// own params struct.
#pragma once

#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/error.h"

namespace hvio {

class ConfigSection;

class Config {
 public:
  static Config fromFile(const std::string& path, const std::vector<std::string>& overrides = {});
  static Config fromString(const std::string& yaml, const std::string& source_name,
                           const std::vector<std::string>& overrides = {});

  ConfigSection root() const;
  // Section at a dotted path ("estimator.frontend"); empty if absent.
  ConfigSection section(const std::string& dotted_path) const;

  // Throws InputError naming the first key that no module read.
  void checkAllKeysUsed() const;
  // The merged tree as YAML text (for run.json's config echo).
  std::string dump() const;
  const YAML::Node& tree() const { return tree_; }

 private:
  friend class ConfigSection;
  struct State;
  Config(const YAML::Node& tree, std::shared_ptr<State> state);
  YAML::Node tree_;
  std::shared_ptr<State> state_;
};

// A condition a config value must meet, in the words an error gives it ("must be > 0").
template <typename T>
struct Check {
  std::function<bool(const T&)> holds;
  std::string what;
};

namespace check_detail {
template <typename T>
std::string text(T value) {
  std::ostringstream out;
  out << value;
  return out.str();
}
}  // namespace check_detail

template <typename T>
Check<T> greaterThan(T bound) {
  return {[bound](const T& v) { return v > bound; }, "must be > " + check_detail::text(bound)};
}
template <typename T>
Check<T> atLeast(T bound) {
  return {[bound](const T& v) { return v >= bound; }, "must be >= " + check_detail::text(bound)};
}
// lo < value < hi.
template <typename T>
Check<T> openInterval(T lo, T hi) {
  return {[lo, hi](const T& v) { return v > lo && v < hi; },
          "must be in (" + check_detail::text(lo) + ", " + check_detail::text(hi) + ")"};
}
// lo <= value <= hi.
template <typename T>
Check<T> closedInterval(T lo, T hi) {
  return {[lo, hi](const T& v) { return v >= lo && v <= hi; },
          "must be in [" + check_detail::text(lo) + ", " + check_detail::text(hi) + "]"};
}

class ConfigSection {
 public:
  ConfigSection(const ConfigSection&) = default;
  ConfigSection& operator=(const ConfigSection& other);

  // Optional keys: if present the value is parsed (type-checked) into *value, otherwise *value
  // keeps its default. Mistyped values throw InputError naming file, line and key.
  void get(const std::string& key, double* value) const;
  void get(const std::string& key, int* value) const;
  void get(const std::string& key, bool* value) const;
  void get(const std::string& key, std::string* value) const;
  void get(const std::string& key, std::vector<double>* value) const;
  // get, then InputError naming the key unless the value (read or default) meets check.
  template <typename T>
  void get(const std::string& key, T* value, const Check<T>& check) const {
    get(key, value);
    if (!check.holds(*value)) throw error(key, check.what);
  }

  // An enumerated string key: names maps each accepted spelling to its value.
  template <typename E>
  void getEnum(const std::string& key, const std::vector<std::pair<std::string, E>>& names,
               E* value) const;

  ConfigSection child(const std::string& key) const;
  bool has(const std::string& key) const;
  const std::string& path() const { return path_; }
  // Full dotted name of a key of this section.
  std::string keyPath(const std::string& key) const;
  // InputError for key of this section with the file and line that set it.
  InputError error(const std::string& key, const std::string& what) const;

 private:
  friend class Config;
  ConfigSection(const YAML::Node& node, std::string path, std::shared_ptr<Config::State> state);
  YAML::Node lookup(const std::string& key) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<Config::State> state_;
};

// The spelling of value in a getEnum table; empty if it has none.
template <typename E>
std::string enumName(const std::vector<std::pair<std::string, E>>& names, E value) {
  for (const auto& [name, v] : names) {
    if (v == value) return name;
  }
  return {};
}

template <typename E>
void ConfigSection::getEnum(const std::string& key,
                            const std::vector<std::pair<std::string, E>>& names, E* value) const {
  std::string text = enumName(names, *value);
  get(key, &text);
  std::string accepted;
  for (const auto& [name, v] : names) {
    if (name == text) {
      *value = v;
      return;
    }
    accepted += (accepted.empty() ? "" : "|") + name;
  }
  throw error(key, "'" + text + "' is not one of " + accepted);
}

}  // namespace hvio
