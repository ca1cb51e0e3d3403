#include "io/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <spdlog/spdlog.h>

#include "core/error.h"

namespace hvio {
namespace {

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::string columnLabel(size_t col, const std::string& name) {
  return "column " + std::to_string(col + 1) + " (" + name + ")";
}

}  // namespace

void CsvRow::expectColumns(const std::vector<std::string>& names) const {
  if (fields_.size() != names.size()) {
    throw InputError(*file_, line_, "",
                     "expected " + std::to_string(names.size()) + " columns (" + names.front() +
                         " ... " + names.back() + "), found " + std::to_string(fields_.size()));
  }
}

void CsvRow::expectAtLeast(size_t n, const std::string& what) const {
  if (fields_.size() < n) {
    throw InputError(*file_, line_, "",
                     "expected at least " + std::to_string(n) + " columns (" + what + "), found " +
                         std::to_string(fields_.size()));
  }
}

double CsvRow::number(size_t col, const std::string& name) const {
  if (col >= fields_.size()) {
    throw InputError(*file_, line_, columnLabel(col, name), "missing column");
  }
  const std::string& s = fields_[col];
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
    throw InputError(*file_, line_, columnLabel(col, name), "'" + s + "' is not a finite number");
  }
  return v;
}

int64_t CsvRow::integer(size_t col, const std::string& name) const {
  if (col >= fields_.size()) {
    throw InputError(*file_, line_, columnLabel(col, name), "missing column");
  }
  const std::string& s = fields_[col];
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) {
    throw InputError(*file_, line_, columnLabel(col, name), "'" + s + "' is not an integer");
  }
  return static_cast<int64_t>(v);
}

CsvReader::CsvReader(std::string path, char delimiter)
    : path_(std::make_shared<const std::string>(std::move(path))),
      in_(*path_),
      delimiter_(delimiter) {
  if (!in_) throw InputError(*path_, 0, "", "cannot open file");
}

bool CsvReader::next(CsvRow* row) {
  std::string raw;
  while (std::getline(in_, raw)) {
    ++line_;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    row->file_ = path_;
    row->line_ = line_;
    row->fields_.clear();
    if (delimiter_ == ' ') {
      std::istringstream words(line);
      std::string word;
      while (words >> word) row->fields_.push_back(word);
      return true;
    }
    size_t start = 0;
    while (true) {
      const size_t comma = line.find(delimiter_, start);
      row->fields_.push_back(trim(line.substr(start, comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return true;
  }
  return false;
}

void checkIncreasing(const CsvRow& row, int64_t previous_t_ns, int64_t t_ns) {
  if (t_ns <= previous_t_ns) {
    throw InputError(row.file(), row.line(), "column 1 (timestamp)",
                     "timestamp " + std::to_string(t_ns) + " does not increase (previous row: " +
                         std::to_string(previous_t_ns) + ")");
  }
}

bool RepeatedTimes::keep(int line, int64_t t_ns) {
  if (previous_t_ns_ && t_ns < *previous_t_ns_) {
    throw InputError(path_, line, field_,
                     "timestamp " + std::to_string(t_ns) +
                         " decreases (previous row: " + std::to_string(*previous_t_ns_) + ")");
  }
  if (previous_t_ns_ && t_ns == *previous_t_ns_) {
    ++repeated_;
    return false;
  }
  previous_t_ns_ = t_ns;
  return true;
}

void RepeatedTimes::warnIfAny() const {
  if (repeated_ > 0) {
    spdlog::warn("{}: {} repeated timestamp{}, the first row of each kept", path_, repeated_,
                 repeated_ == 1 ? "" : "s");
  }
}

}  // namespace hvio
