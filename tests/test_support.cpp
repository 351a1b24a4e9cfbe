#include "tests/test_support.hpp"

#include <fstream>

namespace crashreel::test {

std::filesystem::path SourcePath(std::string_view relative) {
  return std::filesystem::path(CRASHREEL_SOURCE_DIR) / relative;
}

std::filesystem::path ScratchDir(std::string_view name) {
  const auto dir = std::filesystem::path(CRASHREEL_TEST_OUTPUT_DIR) / "scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path WriteFile(const std::filesystem::path& dir, std::string_view name,
                                std::string_view text) {
  const auto path = dir / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

}  // namespace crashreel::test
