#include "sim/kinematics/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace crashreel {
namespace {

std::string Locate(const std::string& file, int line, const std::string& message) {
  if (file.empty()) return message;
  if (line > 0) return file + ":" + std::to_string(line) + ": " + message;
  return file + ": " + message;
}

}  // namespace

Error::Error(const std::string& message) : std::runtime_error(message) {}

Error::Error(const std::string& file, int line, const std::string& message)
    : std::runtime_error(Locate(file, line, message)), file_(file), line_(line) {}

void AssertFail(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "crashreel: internal error: assertion '%s' failed at %s:%d\n", expr, file,
               line);
  std::abort();
}

}  // namespace crashreel
