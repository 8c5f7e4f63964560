#include "cli_support.hpp"

#include "commands.hpp"
#include "throng/core/error.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace throng::app {

Vec3 parse_point(const std::string& flag, const std::string& text) {
  std::vector<double> values;
  std::stringstream s(text);
  std::string part;
  while (std::getline(s, part, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      values.clear();
      break;
    }
  }
  if (values.size() < 2 || values.size() > 3) throw UsageError{flag + " " + text + ": expected X,Y or X,Y,Z in metres"};
  return {values[0], values[1], values.size() == 3 ? values[2] : 0.0};
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0 : sum / static_cast<double>(v.size());
}

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot create file");
  out << text;
  if (!out) throw InputError(path, "cannot write file (disk full?)");
}

}  // namespace throng::app
