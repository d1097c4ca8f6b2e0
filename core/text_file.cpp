#include "core/text_file.hpp"

#include <fstream>
#include <sstream>

#include "core/errors.hpp"

namespace heartemu {

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace heartemu
