#include "surrogate/torch_plugin.hpp"

#include <dlfcn.h>

#include "core/dynamic_module.hpp"
#include "core/errors.hpp"

#ifndef HEARTEMU_TORCH_PLUGIN_PATH
#define HEARTEMU_TORCH_PLUGIN_PATH ""
#endif

namespace heartemu::surrogate {

namespace {

void* load_module() {
  std::string tried;
  if (void* handle = open_module({"libheartemu_torch_plugin.so", "HEARTEMU_TORCH_PLUGIN", HEARTEMU_TORCH_PLUGIN_PATH}, tried)) {
    return handle;
  }
  throw InputError(
      "the libtorch module libheartemu_torch_plugin.so (training and --backend torch) could not be loaded; set "
      "HEARTEMU_TORCH_PLUGIN to its path. Tried:" + tried);
}

}  // namespace

void* torch_plugin_symbol(const std::string& symbol) {
  static void* const handle = load_module();
  void* address = dlsym(handle, symbol.c_str());
  if (!address) throw InputError("the libtorch module has no entry point " + symbol);
  return address;
}

}  // namespace heartemu::surrogate
