// crashreel: thin main; everything else lives in the tested cli library.
#include <signal.h>

#include <iostream>
#include <string>
#include <vector>

#include "tools/crashreel/cli.hpp"
#include "tools/crashreel/heap.hpp"

int main(int argc, char** argv) {
  crashreel::ConfigureHeap();
  // The first SIGINT/SIGTERM asks the command to stop and clean up (it checks between frames and
  // simulation steps); a second one ends the program at once (SA_RESETHAND).
  struct sigaction action = {};
  action.sa_handler = [](int signal) { crashreel::cli::g_interrupted = signal; };
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::ios::sync_with_stdio(false);
  const std::vector<std::string> args(argv + 1, argv + argc);
  return crashreel::cli::Run(args, std::cout, std::cerr);
}
