#pragma once
// Paths and scratch files shared by the test suites.

#include <filesystem>
#include <string>
#include <string_view>

namespace crashreel::test {

/// A file of the source tree, e.g. SourcePath("tests/data/cube.obj").
std::filesystem::path SourcePath(std::string_view relative);
/// A fresh (emptied) scratch folder for one test under build/test-output/.
std::filesystem::path ScratchDir(std::string_view name);
/// Writes `text` to `dir/name` and returns the path.
std::filesystem::path WriteFile(const std::filesystem::path& dir, std::string_view name,
                                std::string_view text);
/// A file's bytes ("" when it cannot be read, so a comparison fails rather than throws).
std::string Slurp(const std::filesystem::path& path);

}  // namespace crashreel::test
