#pragma once
// Typed error for anything a user hands us (files, configs, flags). It carries
// where the problem is so the message reads "file:line: reason"; the command
// line front-ends turn it into exit status 2.

#include <stdexcept>
#include <string>

namespace gp {

class InputError : public std::runtime_error {
 public:
  // line <= 0 means "the file as a whole".
  InputError(std::string file, int line, const std::string& reason);
  // "file:line:column: reason" (column 1-based; <= 0 means none), for syntax errors.
  InputError(std::string file, int line, int column, const std::string& reason);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_;
  int column_ = 0;
  std::string reason_;
};

// Exit status for bad user input, shared by every binary.
inline constexpr int kExitBadInput = 2;

}  // namespace gp
