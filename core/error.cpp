#include "core/error.hpp"

#include <fmt/format.h>

namespace rocklab::core {

std::string Error::ToString() const {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) out += fmt::format(":{}", where.line);
    out += ": ";
  } else if (where.line > 0) {
    out += fmt::format("line {}: ", where.line);
  }
  if (where.column > 0 && where.key.empty()) out += fmt::format("column {}: ", where.column);
  if (where.column > 0 && !where.key.empty()) {
    out += fmt::format("column {} '{}': ", where.column, where.key);
  }
  out += what;
  if (!expected.empty()) out += ": " + expected;
  return out;
}

void ErrorList::Add(Error error) { errors_.push_back(std::move(error)); }

void ErrorList::Add(Location where, std::string what, std::string expected) {
  errors_.push_back(Error{std::move(where), std::move(what), std::move(expected)});
}

void ErrorList::ThrowIfAny() const {
  if (!errors_.empty()) throw InputError(errors_);
}

namespace {
std::string JoinErrors(const std::vector<Error>& errors) {
  std::string out;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    if (i > 0) out += '\n';
    out += errors[i].ToString();
  }
  return out;
}

std::string DescribeNumerical(const std::string& what, const NumericalContext& c) {
  std::string out = what;
  if (c.step) out += fmt::format(" (step {}", *c.step);
  if (c.time) out += fmt::format("{}t = {:.6g} s", c.step ? ", " : " (", *c.time);
  if (c.entity) {
    out += fmt::format("{}{} {}", (c.step || c.time) ? ", " : " (",
                       c.entity_kind.empty() ? "index" : c.entity_kind, *c.entity);
  }
  if (c.step || c.time || c.entity) out += ")";
  return out;
}
}  // namespace

InputError::InputError(std::vector<Error> errors)
    : std::runtime_error(JoinErrors(errors)), errors_(std::move(errors)) {}

InputError::InputError(Error error) : InputError(std::vector<Error>{std::move(error)}) {}

NumericalError::NumericalError(std::string what, NumericalContext context)
    : std::runtime_error(DescribeNumerical(what, context)), context_(std::move(context)) {}

void ThrowCheckFailure(const char* condition, const char* file, int line,
                       const std::string& message) {
  throw std::logic_error(
      fmt::format("{}:{}: check '{}' failed: {}", file, line, condition, message));
}

}  // namespace rocklab::core
