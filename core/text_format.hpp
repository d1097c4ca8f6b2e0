#pragma once
/// @file text_format.hpp
/// Locale-independent number formatting and small string utilities shared by writers.

#include <string>
#include <vector>

namespace heartemu {

/// Shortest form that reads well: up to 6 significant digits ("0.0075", "1.2e+13", "inf").
std::string format_number(double value);
/// format_number, or "n/a" where the value is not finite (the tables of the report pages).
std::string format_number_or_na(double value);
/// Round-trip exact form (17 significant digits trimmed), valid TOML/JSON ("nan" excluded).
std::string format_number_exact(double value);
/// A double-quoted string with backslash escapes, valid in TOML and JSON.
std::string quote_string(const std::string& value);
/// Edit distance (insertions, deletions, substitutions), case-sensitive.
std::size_t edit_distance(const std::string& a, const std::string& b);
std::vector<std::string> split(const std::string& text, char separator);
bool starts_with(const std::string& text, const std::string& prefix);

}  // namespace heartemu
