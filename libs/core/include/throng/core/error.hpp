#pragma once
// Errors that reach the user. The command-line program prints them as one
// line, "error: FILE:LINE: message", and exits 1 for bad input.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace throng {

class InputError : public std::runtime_error {
 public:
  // `line` is 1-based, 0 when the format has no lines (binary files).
  InputError(std::filesystem::path file, std::string message, int line = 0);
  explicit InputError(std::string message);

  const std::filesystem::path& file() const { return file_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::filesystem::path file_;
  std::string message_;
  int line_ = 0;
};

}  // namespace throng
