#pragma once
// Recoverable failures carry the place and what was expected; `main` prints them once as
// "nprt: error: <file>:<line>: <message>" (ARCHITECTURE.md, "Errors").

#include <stdexcept>
#include <string>

namespace nprt {

class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// An input file that does not parse: `file:line: message` (line 0 = no line, e.g. binary data).
class FileError : public Error {
public:
  FileError(const std::string& file, std::size_t line, const std::string& message)
      : Error(compose(file, line, message)) {}

private:
  // Appends rather than chains operator+ (GCC 12 warns falsely, -Wrestrict, on the chain).
  static std::string compose(const std::string& file, std::size_t line, const std::string& message) {
    std::string s = file;
    if (line > 0) s.append(":").append(std::to_string(line));
    s.append(": ").append(message);
    return s;
  }
};

} // namespace nprt
