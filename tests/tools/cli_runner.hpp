#pragma once
// Runs the crashreel command line in-process and keeps what it printed.

#include <sstream>
#include <string>
#include <vector>

#include "tools/crashreel/cli.hpp"

namespace crashreel::test {

struct Result {
  int code;
  std::string out, err;
};

inline Result Cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = cli::Run(args, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace crashreel::test
