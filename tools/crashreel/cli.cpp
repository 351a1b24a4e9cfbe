#include "tools/crashreel/cli.hpp"

#include <ostream>

namespace crashreel::cli {

int Run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  (void)args;
  (void)out;
  err << "crashreel: not implemented yet\n";
  return 2;
}

}  // namespace crashreel::cli
