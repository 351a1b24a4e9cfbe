#include "tests/test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace crashreel::test {

std::filesystem::path SourcePath(std::string_view relative) {
  return std::filesystem::path(CRASHREEL_SOURCE_DIR) / relative;
}

std::filesystem::path ScratchDir(std::string_view name) {
  // One folder per test as well as per name: ctest runs the cases of a parameterised test as
  // parallel processes, and a shared folder let one case delete another's files.
  std::string test = "none";
  if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) {
    test = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : test)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.') c = '_';
  }
  const auto dir = std::filesystem::path(CRASHREEL_TEST_OUTPUT_DIR) / "scratch" / test / name;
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

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace crashreel::test
