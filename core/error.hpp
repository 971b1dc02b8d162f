// Errors of rocklab: what went wrong, where, and what was expected.
//
// Bad input (a config key, a CSV cell, an image) is reported as a list of core::Error values
// carried by one core::InputError, so that a user sees every problem of a file at once; the app
// exits with code 2 for it. A simulation or solver that fails while running throws
// core::NumericalError (exit code 1) with the step, time and entity where it failed.
// Programmer misuse (a call in the wrong order, a violated precondition) is caught by
// ROCKLAB_CHECK, which throws std::logic_error naming the source line.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rocklab::core {

// Where a problem is. Every field is optional; the formatted message shows the ones that are set.
struct Location {
  std::string file;  // input file as the user named it
  int line = 0;      // 1-based line in `file`; 0 when not known
  int column = 0;    // 1-based column (CSV column index, TOML column); 0 when not known
  std::string key;   // dotted config key ("bond.tensile_strength") or CSV column name
};

// One problem with the input.
struct Error {
  Location where;
  std::string what;      // what is wrong, e.g. "bond.tensile_strength = -1"
  std::string expected;  // what was expected, e.g. "must be > 0"; may be empty

  // "scene.toml:14: bond.tensile_strength = -1: must be > 0"
  std::string ToString() const;
};

// Collects problems while a whole input is read, so all of them are reported together.
class ErrorList {
 public:
  void Add(Error error);
  void Add(Location where, std::string what, std::string expected = {});
  bool empty() const { return errors_.empty(); }
  std::size_t size() const { return errors_.size(); }
  const std::vector<Error>& errors() const { return errors_; }
  // Throws InputError with every collected problem when there is at least one.
  void ThrowIfAny() const;

 private:
  std::vector<Error> errors_;
};

// Bad input: a config, a data file, a command-line value. The app exits with code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Error> errors);
  explicit InputError(Error error);
  const std::vector<Error>& errors() const { return errors_; }

 private:
  std::vector<Error> errors_;
};

// Where a numerical failure happened; fields that do not apply stay unset.
struct NumericalContext {
  std::optional<std::int64_t> step;    // time step or iteration
  std::optional<double> time;          // s
  std::optional<std::int64_t> entity;  // particle, bond, subset or sample index
  std::string entity_kind;             // "particle", "bond", "subset", ...
};

// A computation that failed while running (blow-up, NaN, non-physical state). Exit code 1.
class NumericalError : public std::runtime_error {
 public:
  NumericalError(std::string what, NumericalContext context);
  const NumericalContext& context() const { return context_; }

 private:
  NumericalContext context_;
};

// A failure of the environment while running (a file that cannot be written, a helper program
// that is missing or failed). Exit code 1.
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void ThrowCheckFailure(const char* condition, const char* file, int line,
                                    const std::string& message);

}  // namespace rocklab::core

// Precondition check for programmer errors; throws std::logic_error with the failed condition.
#define ROCKLAB_CHECK(condition, message)                                            \
  do {                                                                               \
    if (!(condition)) {                                                              \
      ::rocklab::core::ThrowCheckFailure(#condition, __FILE__, __LINE__, (message)); \
    }                                                                                \
  } while (false)
