// crashreel-assetgen ASSET_DIR: writes the default assets (occupant, seats, postures, example
// run). `build/crashreel-assetgen assets` regenerates the checked-in set.
#include <iostream>

#include "sim/kinematics/error.hpp"
#include "tools/assetgen/assets.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: crashreel-assetgen ASSET_DIR\n";
    return 1;
  }
  try {
    crashreel::assetgen::GenerateAssets(argv[1]);
  } catch (const crashreel::Error& e) {
    std::cerr << "crashreel-assetgen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
