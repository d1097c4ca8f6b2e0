#pragma once
/// @file torch_plugin.hpp
/// The libtorch parts of heartemu (surrogate/torch_backend.cpp: `--backend torch`;
/// training/train/train_torch.cpp: the fit of `heartemu train`) live in a module,
/// libheartemu_torch_plugin.so, loaded on first use. Why: Debian's libtorch binds all its symbols
/// and registers its operators when it is loaded, 0.61 s of start-up that every `heartemu` command
/// (and every test process) paid while it was linked in, though only training and the torch
/// backend use it (docs/emulators.md §7).
///
/// The module is looked up at $HEARTEMU_TORCH_PLUGIN, else where the build put it, else next to the
/// executable. InputError when it cannot be loaded, naming the paths tried.

#include <string>

namespace heartemu::surrogate {

/// The address of `symbol` (an extern "C" entry point) in the torch module, loading it once.
void* torch_plugin_symbol(const std::string& symbol);

}  // namespace heartemu::surrogate
