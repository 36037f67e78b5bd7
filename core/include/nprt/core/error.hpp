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

/// A command line that asks for something that is not there (an unknown name, a value out of
/// range): `main` exits with status 2 for it, as for CLI11's own usage errors.
class UsageError : public Error {
public:
  using Error::Error;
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
    s.append(": ");
    // The message quotes the file's own bytes: control bytes (a NUL would end the line on the
    // terminal, an ESC would drive it) are written as \xHH, and a quoted token is cut after
    // kQuoted bytes, so one line stays one readable line whatever the file holds.
    constexpr std::size_t kQuoted = 160;
    std::size_t inQuote = 0;
    bool quoted = false;
    for (std::size_t i = 0; i < message.size(); ++i) {
      const auto c = static_cast<unsigned char>(message[i]);
      if (c == '\'') {
        quoted = !quoted, inQuote = 0;
        s.push_back('\'');
        continue;
      }
      if (quoted && ++inQuote > kQuoted) {
        const std::size_t close = message.find('\'', i);
        const std::size_t skip = (close == std::string::npos ? message.size() : close) - i;
        s.append("... (").append(std::to_string(skip)).append(" more bytes)");
        i += skip - 1;
        continue;
      }
      if (c < 0x20 || c == 0x7f) {
        static constexpr char kHex[] = "0123456789abcdef";
        s.append("\\x").push_back(kHex[c >> 4]);
        s.push_back(kHex[c & 15]);
      } else {
        s.push_back(static_cast<char>(c));
      }
    }
    if (constexpr std::size_t kMax = 1024; s.size() > kMax) s.resize(kMax), s.append("..."); // whatever the quotes
    return s;
  }
};

} // namespace nprt
