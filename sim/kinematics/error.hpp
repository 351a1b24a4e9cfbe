#pragma once
/// @file
/// The one root of every error caused by untrusted input (files, flags).

#include <stdexcept>
#include <string>

namespace crashreel {

/// Bad input: a file, a flag, a value. The message reads `file:line: message` when the input is
/// a text file with lines, `file: message` for other files and plain `message` otherwise.
/// Tools map it to exit code 1.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  /// `line <= 0` means the position is unknown or the file has no lines.
  Error(const std::string& file, int line, const std::string& message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_ = 0;
};

/// Bad command-line usage (unknown flag, missing argument). Also exit code 1.
class UsageError : public Error {
 public:
  using Error::Error;
};

/// Always-on assertion for programmer errors (never for bad input).
[[noreturn]] void AssertFail(const char* expr, const char* file, int line);

}  // namespace crashreel

#define CRASHREEL_ASSERT(expr) \
  ((expr) ? static_cast<void>(0) : ::crashreel::AssertFail(#expr, __FILE__, __LINE__))
