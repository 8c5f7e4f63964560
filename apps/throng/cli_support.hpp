#pragma once
// Small helpers shared by the subcommands.

#include "throng/core/vec.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace throng::app {

// "X,Y" or "X,Y,Z" in metres (Z defaults to 0); throws UsageError naming
// `flag` otherwise.
Vec3 parse_point(const std::string& flag, const std::string& text);

double median(std::vector<double> values);  // 0 for none
double mean(const std::vector<double>& values);

// `text` quoted for a POSIX shell: safe whatever it contains.
std::string shell_quote(const std::string& text);

// Writes `text` to `path`; throws InputError naming the file when it cannot.
void write_text_file(const std::filesystem::path& path, const std::string& text);

}  // namespace throng::app
