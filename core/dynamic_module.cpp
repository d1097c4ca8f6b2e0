#include "core/dynamic_module.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace heartemu {

namespace {
std::string executable_directory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}
}  // namespace

void* open_module(const ModuleSearch& search, std::string& tried) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv(search.environment_variable.c_str()); env && *env) candidates.push_back(env);
  if (!search.build_path.empty()) candidates.push_back(search.build_path);
  if (const std::string dir = executable_directory(); !dir.empty()) {
    candidates.push_back(dir + "/" + search.file_name);
    candidates.push_back(dir + "/../lib/" + search.file_name);
  }
  tried.clear();
  for (const auto& path : candidates) {
    if (!std::filesystem::exists(path)) {
      tried += "\n  " + path + ": not found";
      continue;
    }
    if (void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) return handle;
    tried += "\n  " + path + ": " + dlerror();
  }
  return nullptr;
}

}  // namespace heartemu
