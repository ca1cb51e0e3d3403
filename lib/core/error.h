// Errors the library reports for bad input. Apps turn InputError into exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace hvio {

// Bad user input: a file, a line in it (0 if not applicable) and the offending field.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string field, const std::string& what);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
};

}  // namespace hvio
