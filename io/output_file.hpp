#pragma once
/// @file
/// Atomic outputs: write under a temporary name in the target folder, rename when complete, so
/// a failed or interrupted run leaves nothing under the requested name.

#include <filesystem>

namespace crashreel {

class OutputFile {
 public:
  /// Throws crashreel::Error when the folder of `path` does not exist.
  explicit OutputFile(std::filesystem::path path);
  ~OutputFile();  ///< removes the temporary file unless Commit() was called
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Where to write: a hidden sibling of the final path with the same extension.
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& path() const { return path_; }
  /// Renames the temporary file to the requested name.
  void Commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

/// Throws crashreel::Error naming `path` unless its parent folder exists.
void RequireOutputFolder(const std::filesystem::path& path);

}  // namespace crashreel
