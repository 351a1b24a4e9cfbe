#include "sim/kinematics/module_loader.hpp"

#include <dlfcn.h>

#include <system_error>
#include <vector>

namespace crashreel {

namespace fs = std::filesystem;

void* OpenModuleSymbol(const ModuleFile& module, const char* symbol, std::string* problem) {
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(program.parent_path() / module.file_name);
  if (candidates.empty() || candidates.front() != module.built) candidates.push_back(module.built);
  std::string tried;
  for (const fs::path& candidate : candidates) {
    if (!fs::exists(candidate, ec)) {
      tried += (tried.empty() ? "" : ", ") + candidate.string();
      continue;
    }
    void* handle = ::dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = ::dlerror();
      *problem = std::string("cannot load ") + module.what + " " + candidate.string() + ": " +
                 (why ? why : "unknown error") + " (" + module.needs + ")";
      return nullptr;
    }
    void* entry = ::dlsym(handle, symbol);
    if (!entry)
      *problem = std::string(module.what) + " " + candidate.string() +
                 " is not from this build of crashreel (rebuild it)";
    return entry;
  }
  *problem = std::string(module.what) + " is missing (looked for " + tried +
             "); build it with: cmake --build build";
  return nullptr;
}

}  // namespace crashreel
