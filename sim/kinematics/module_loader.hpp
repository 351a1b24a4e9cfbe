#pragma once
/// @file
/// Opening crashreel's own shared modules (the movie module crashreel-video.so, the GL module
/// crashreel-gl.so): built beside the programs from the same tree, opened when first needed so
/// that a program which never writes a movie or draws does not load libav or libOSMesa (and
/// LLVM) at start-up.

#include <filesystem>
#include <string>

namespace crashreel {

/// Where a module is looked for: beside the running program (an installed or copied build),
/// then `built`, where this build made it (the test programs run from build/tests/).
struct ModuleFile {
  const char* what;             ///< for messages: "the movie module"
  const char* file_name;        ///< e.g. "crashreel-gl.so"
  std::filesystem::path built;  ///< the build's own copy
  const char* needs;            ///< appended when the loader fails: "movies need libav; ..."
};

/// Opens the first of the module's files that exists (RTLD_NOW | RTLD_LOCAL, never closed) and
/// returns its `symbol`, or null with `*problem` saying what failed: every file looked for when
/// none exists, else the loader's message or the missing symbol.
void* OpenModuleSymbol(const ModuleFile& module, const char* symbol, std::string* problem);

}  // namespace crashreel
