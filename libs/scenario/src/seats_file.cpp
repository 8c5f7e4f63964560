#include "throng/scenario/seats_file.hpp"

#include "throng/core/error.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

namespace throng::scenario {

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view field =
        line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) field.remove_prefix(1);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\t' || field.back() == '\r'))
      field.remove_suffix(1);
    fields.push_back(field);
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

std::optional<double> to_number(std::string_view field) {
  double v = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (error != std::errc() || end != field.data() + field.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

std::vector<Vec3> read_seats(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec) || !in) throw InputError(path, "no such seats file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "empty seats file: expected a header line such as x,y,z", 1);
  std::vector<std::string> header;  // owned: `line` is reused below
  for (std::string_view name : split(line)) header.emplace_back(name);
  std::optional<std::size_t> x, y, z;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "x") x = i;
    if (header[i] == "y") y = i;
    if (header[i] == "z") z = i;
  }
  if (!x || !y) throw InputError(path, "the header needs columns x and y", 1);

  std::vector<Vec3> seats;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string_view> fields = split(line);
    if (fields.size() != header.size())
      throw InputError(
          path, "expected " + std::to_string(header.size()) + " fields, got " + std::to_string(fields.size()), number);
    Vec3 p(0, 0, 0);
    const std::optional<std::size_t> columns[3] = {x, y, z};
    for (int k = 0; k < 3; ++k) {
      if (!columns[k]) continue;
      const std::optional<double> v = to_number(fields[*columns[k]]);
      if (!v) throw InputError(path, header[*columns[k]] + ": not a number", number);
      p[k] = *v;
    }
    seats.push_back(p);
  }
  if (seats.empty()) throw InputError(path, "no seats after the header", 1);
  return seats;
}

}  // namespace throng::scenario
