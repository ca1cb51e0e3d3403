// Minimal JSON document builder for run.json and metrics.json (read back with yaml-cpp, which
// parses JSON). Keys keep insertion order; a number is written as the shortest text that reads
// back as the same double, a non-finite one as null.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace hvio {

class Json {
 public:
  Json() = default;     // null
  Json(double v);       // NOLINT(google-explicit-constructor): values convert implicitly
  Json(int v);          // NOLINT(google-explicit-constructor)
  Json(int64_t v);      // NOLINT(google-explicit-constructor)
  Json(size_t v);       // NOLINT(google-explicit-constructor)
  Json(bool v);         // NOLINT(google-explicit-constructor)
  Json(const char* v);  // NOLINT(google-explicit-constructor)
  Json(std::string v);  // NOLINT(google-explicit-constructor)
  template <typename T>
  Json(const std::optional<T>& v)  // NOLINT(google-explicit-constructor): nullopt is null
      : Json(v ? Json(*v) : Json()) {}

  static Json object();
  static Json array();

  // Object member (creates the object if this is null); returns the member for chaining.
  Json& operator[](const std::string& key);
  // Appends to an array (creates the array if this is null).
  void push(Json value);

  void dump(std::ostream& out, int indent = 2) const;
  std::string dump(int indent = 2) const;

 private:
  enum class Kind { kNull, kNumber, kInteger, kBool, kString, kObject, kArray };
  void write(std::ostream& out, int indent, int depth) const;

  Kind kind_ = Kind::kNull;
  double number_ = 0.0;
  int64_t integer_ = 0;
  bool bool_ = false;
  std::string string_;
  std::vector<std::pair<std::string, Json>> members_;
  std::vector<Json> items_;
};

}  // namespace hvio
