#pragma once
/// @file
/// The crashreel command line as a library: main() only calls Run().

#include <atomic>
#include <iosfwd>
#include <string>
#include <vector>

namespace crashreel::cli {

/// Set by main's SIGINT/SIGTERM handler; long commands stop at the next frame and remove
/// their partial output.
extern std::atomic<bool> g_interrupted;

/// Runs one command line (without the program name). Returns the exit code: 0 ok, 1 bad input
/// or usage, 2 internal failure. Messages go to `out` and `err`.
int Run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace crashreel::cli
