#pragma once
/// @file text_file.hpp
/// Reading a whole input file (a spec, a model, a CSV) as text.

#include <string>

namespace heartemu {

/// The bytes of the file at `path`. InputError "PATH: cannot open" when it cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace heartemu
