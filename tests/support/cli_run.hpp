#pragma once
// Helpers of the end-to-end tests that run the heartemu binary (HEARTEMU_EXE, defined per test target
// as $<TARGET_FILE:heartemu>) and read what it wrote.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace heartemu::test_support {

/// Runs `heartemu ARGUMENTS` with stdout and stderr into `output`; returns the exit status (-1 if killed).
inline int run_heartemu(const std::string& arguments, const std::string& output = "/dev/null") {
  const std::string command = std::string(HEARTEMU_EXE) + " " + arguments + " > " + output + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The whole file as text ("" when it cannot be read).
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The number after the regular expression `pattern` and a colon in a JSON text (−1 when absent).
inline double json_number_after(const std::string& json, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex(pattern + R"(\s*:\s*([-+0-9.eE]+))"))) return -1.0;
  return std::stod(m[1]);
}

}  // namespace heartemu::test_support
