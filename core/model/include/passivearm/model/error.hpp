// The three kinds of error in passivearm.
//
// 1. Bad user input throws InvalidInput, whose message names the field and says
//    "expected X, got Y".
// 2. A broken internal invariant is caught by PASSIVEARM_CHECK, which is on in every build type.
// 3. A numerical outcome (singularity, solver failure) is never an exception: it is a status
//    value returned to the caller (ControlStatus, RunStatus, FitStatus).
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace passivearm {

class InvalidInput : public std::invalid_argument {
 public:
  InvalidInput(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message),
        field_(std::move(field)),
        message_(message) {}
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }  // what() without the field

 protected:
  // For messages that already say where the field is (a config's file:line: path).
  InvalidInput(std::string field, const std::string& message, const std::string& what)
      : std::invalid_argument(what), field_(std::move(field)), message_(message) {}

 private:
  std::string field_, message_;
};

// A number as a message shows it. By default the shortest text that reads back as the same
// double, for values a user wrote ("-3", "1e-07", "0.30000000000000004"), where std::to_string
// gives six decimals ("0.000000"); with `significant_digits` > 0 rounded to that many, for
// computed values (a time or a measure in a status message: "2.172", "0.0188108").
std::string NumberText(double v, int significant_digits = 0);

// Throws InvalidInput("field: expected <expected>, got <got>").
template <typename T>
[[noreturn]] void ThrowExpected(const std::string& field, const std::string& expected,
                                const T& got) {
  std::ostringstream os;
  os.precision(12);  // a user's value as written, a computed one without its rounding noise
  os << "expected " << expected << ", got " << got;
  throw InvalidInput(field, os.str());
}

template <typename T>
void Require(bool ok, const std::string& field, const std::string& expected, const T& got) {
  if (!ok) ThrowExpected(field, expected, got);
}

[[noreturn]] void InvariantFailed(const char* condition, const char* file, int line);

}  // namespace passivearm

#define PASSIVEARM_CHECK(condition)                                  \
  do {                                                               \
    if (!(condition)) {                                              \
      ::passivearm::InvariantFailed(#condition, __FILE__, __LINE__); \
    }                                                                \
  } while (false)
