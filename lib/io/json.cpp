#include "io/json.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include <spdlog/fmt/fmt.h>

namespace hvio {
namespace {

void writeString(std::ostream& out, const std::string& s) {
  out << '"';
  for (const char c : s) {
    switch (c) {
      case '"':
        out << "\\\"";
        break;
      case '\\':
        out << "\\\\";
        break;
      case '\n':
        out << "\\n";
        break;
      case '\t':
        out << "\\t";
        break;
      case '\r':
        out << "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << static_cast<int>(c)
              << std::dec << std::setfill(' ');
        } else {
          out << c;
        }
    }
  }
  out << '"';
}

}  // namespace

Json::Json(double v) : kind_(Kind::kNumber), number_(v) {}
Json::Json(int v) : kind_(Kind::kInteger), integer_(v) {}
Json::Json(int64_t v) : kind_(Kind::kInteger), integer_(v) {}
Json::Json(size_t v) : kind_(Kind::kInteger), integer_(static_cast<int64_t>(v)) {}
Json::Json(bool v) : kind_(Kind::kBool), bool_(v) {}
Json::Json(const char* v) : kind_(Kind::kString), string_(v) {}
Json::Json(std::string v) : kind_(Kind::kString), string_(std::move(v)) {}

Json Json::object() {
  Json j;
  j.kind_ = Kind::kObject;
  return j;
}

Json Json::array() {
  Json j;
  j.kind_ = Kind::kArray;
  return j;
}

Json& Json::operator[](const std::string& key) {
  if (kind_ == Kind::kNull) kind_ = Kind::kObject;
  for (auto& [k, v] : members_) {
    if (k == key) return v;
  }
  members_.emplace_back(key, Json());
  return members_.back().second;
}

void Json::push(Json value) {
  if (kind_ == Kind::kNull) kind_ = Kind::kArray;
  items_.push_back(std::move(value));
}

void Json::write(std::ostream& out, int indent, int depth) const {
  const std::string pad(static_cast<size_t>(indent * (depth + 1)), ' ');
  const std::string pad_close(static_cast<size_t>(indent * depth), ' ');
  const char* nl = indent > 0 ? "\n" : "";
  switch (kind_) {
    case Kind::kNull:
      out << "null";
      return;
    case Kind::kNumber:
      if (std::isfinite(number_)) {
        // The shortest text that reads back as the same double.
        out << fmt::format("{}", number_);
      } else {
        out << "null";
      }
      return;
    case Kind::kInteger:
      out << integer_;
      return;
    case Kind::kBool:
      out << (bool_ ? "true" : "false");
      return;
    case Kind::kString:
      writeString(out, string_);
      return;
    case Kind::kObject:
      if (members_.empty()) {
        out << "{}";
        return;
      }
      out << '{' << nl;
      for (size_t i = 0; i < members_.size(); ++i) {
        out << pad;
        writeString(out, members_[i].first);
        out << (indent > 0 ? ": " : ":");
        members_[i].second.write(out, indent, depth + 1);
        out << (i + 1 < members_.size() ? "," : "") << nl;
      }
      out << pad_close << '}';
      return;
    case Kind::kArray:
      if (items_.empty()) {
        out << "[]";
        return;
      }
      out << '[' << nl;
      for (size_t i = 0; i < items_.size(); ++i) {
        out << pad;
        items_[i].write(out, indent, depth + 1);
        out << (i + 1 < items_.size() ? "," : "") << nl;
      }
      out << pad_close << ']';
      return;
  }
}

void Json::dump(std::ostream& out, int indent) const { write(out, indent, 0); }

std::string Json::dump(int indent) const {
  std::ostringstream out;
  write(out, indent, 0);
  return out.str();
}

}  // namespace hvio
