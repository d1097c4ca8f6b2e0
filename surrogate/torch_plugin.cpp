#include "surrogate/torch_plugin.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "core/errors.hpp"

#ifndef HEARTEMU_TORCH_PLUGIN_PATH
#define HEARTEMU_TORCH_PLUGIN_PATH ""
#endif

namespace heartemu::surrogate {

namespace {

constexpr const char* kModuleName = "libheartemu_torch_plugin.so";

std::string executable_directory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

void* load_module() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("HEARTEMU_TORCH_PLUGIN"); env && *env) candidates.push_back(env);
  if (*HEARTEMU_TORCH_PLUGIN_PATH) candidates.push_back(HEARTEMU_TORCH_PLUGIN_PATH);
  if (const std::string dir = executable_directory(); !dir.empty()) {
    candidates.push_back(dir + "/" + kModuleName);
    candidates.push_back(dir + "/../lib/" + kModuleName);
  }
  std::string tried;
  for (const auto& path : candidates) {
    if (!std::filesystem::exists(path)) {
      tried += "\n  " + path + ": not found";
      continue;
    }
    if (void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) return handle;
    tried += "\n  " + path + ": " + dlerror();
  }
  throw InputError(std::string("the libtorch module ") + kModuleName +
                   " (training and --backend torch) could not be loaded; set HEARTEMU_TORCH_PLUGIN to its path. Tried:" + tried);
}

}  // namespace

void* torch_plugin_symbol(const std::string& symbol) {
  static void* const handle = load_module();
  void* address = dlsym(handle, symbol.c_str());
  if (!address) throw InputError("the libtorch module has no entry point " + symbol);
  return address;
}

}  // namespace heartemu::surrogate
