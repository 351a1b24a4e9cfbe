#pragma once
/// @file
/// PNG stills through libpng.

#include <filesystem>

#include "sim/kinematics/mesh.hpp"

namespace crashreel {

/// Writes an RGBA image as an 8-bit RGB PNG (alpha dropped: frames are opaque), atomically.
void WritePng(const std::filesystem::path& path, const Image& image);
/// Reads any 8/16-bit PNG into RGBA. Throws crashreel::Error naming the file.
Image ReadPng(const std::filesystem::path& path);

}  // namespace crashreel
