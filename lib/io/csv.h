// Streaming reader for the comma-separated files of ASL datasets: '#' header lines, units in
// the header, optional spaces after commas, '\n' or '\r\n' line ends. Every error names the
// file, the line and the column.
#pragma once

#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hvio {

class CsvRow {
 public:
  int line() const { return line_; }
  size_t size() const { return fields_.size(); }
  const std::string& file() const { return *file_; }

  // Throws InputError unless the row has exactly names.size() columns.
  void expectColumns(const std::vector<std::string>& names) const;
  // Throws InputError unless the row has at least n columns.
  void expectAtLeast(size_t n, const std::string& what) const;

  const std::string& text(size_t col) const { return fields_.at(col); }
  // Finite number in column col, or InputError naming the column.
  double number(size_t col, const std::string& name) const;
  int64_t integer(size_t col, const std::string& name) const;

 private:
  friend class CsvReader;
  std::shared_ptr<const std::string> file_;
  int line_ = 0;
  std::vector<std::string> fields_;
};

class CsvReader {
 public:
  // Throws InputError if the file cannot be opened. delimiter ' ' splits on runs of blanks
  // (TUM files); any other character splits on that character.
  explicit CsvReader(std::string path, char delimiter = ',');

  // Reads the next data row, skipping blank and '#' lines. Returns false at the end.
  bool next(CsvRow* row);
  const std::string& path() const { return *path_; }

 private:
  std::shared_ptr<const std::string> path_;
  std::ifstream in_;
  char delimiter_;
  int line_ = 0;
};

// Reads every row of a time-indexed CSV, checking that column 0 (timestamp in ns) strictly
// increases. fn(row, t_ns) is called per row. For sensor streams (images, IMU), where a repeated
// time is a clock or driver fault that would give a zero time step; reference and estimate
// files use RepeatedTimes instead.
template <typename Fn>
void forEachTimedRow(const std::string& path, Fn&& fn);

// Throws InputError if t_ns does not strictly increase over previous_t_ns.
void checkIncreasing(const CsvRow& row, int64_t previous_t_ns, int64_t t_ns);

// Time order of the rows of a reference or estimate file (trajectories, RTK fixes), as evo reads
// them: a row at the time of the row before is dropped, the first row at each time kept (files
// written at 0.1 ms resolution repeat times), and the drops are counted for one warning. A time
// before the previous row's is an InputError naming the file and line.
class RepeatedTimes {
 public:
  // field names the time in errors.
  explicit RepeatedTimes(std::string path, std::string field = "column 1 (timestamp)")
      : path_(std::move(path)), field_(std::move(field)) {}

  // True if the row at t_ns (on line `line`) is kept, false if it repeats the previous time.
  bool keep(int line, int64_t t_ns);
  int repeated() const { return repeated_; }
  // Logs "<file>: N repeated timestamps, the first row of each kept" if any row was dropped.
  void warnIfAny() const;

 private:
  std::string path_;
  std::string field_;
  std::optional<int64_t> previous_t_ns_;
  int repeated_ = 0;
};

template <typename Fn>
void forEachTimedRow(const std::string& path, Fn&& fn) {
  CsvReader reader(path);
  CsvRow row;
  bool first = true;
  int64_t previous_t_ns = 0;
  while (reader.next(&row)) {
    const int64_t t_ns = row.integer(0, "timestamp");
    if (!first) checkIncreasing(row, previous_t_ns, t_ns);
    first = false;
    previous_t_ns = t_ns;
    fn(row, t_ns);
  }
}

}  // namespace hvio
