#include "core/error.h"

namespace hvio {
namespace {

std::string formatInputError(const std::string& file, int line, const std::string& field,
                             const std::string& what) {
  std::string msg = file;
  if (line > 0) msg += ":" + std::to_string(line);
  if (!field.empty()) msg += ": field '" + field + "'";
  return msg + ": " + what;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, const std::string& what)
    : std::runtime_error(formatInputError(file, line, field, what)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

}  // namespace hvio
