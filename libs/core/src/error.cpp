#include "throng/core/error.hpp"

#include <sstream>

namespace throng {

namespace {
std::string compose(const std::filesystem::path& file, int line, const std::string& message) {
  std::ostringstream s;
  if (!file.empty()) {
    s << file.string();
    if (line > 0) s << ':' << line;
    s << ": ";
  }
  s << message;
  return s.str();
}
}  // namespace

InputError::InputError(std::filesystem::path file, std::string message, int line)
    : std::runtime_error(compose(file, line, message)),
      file_(std::move(file)),
      message_(std::move(message)),
      line_(line) {}

InputError::InputError(std::string message) : std::runtime_error(message), message_(std::move(message)) {}

}  // namespace throng
