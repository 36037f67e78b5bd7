#pragma once
// Line-by-line tokenizer for the text formats: knows line numbers, strips '#' comments (OFF, OBJ),
// treats CR as white space (CRLF files), and parses numbers with std::from_chars (locale-free).

#include "nprt/core/error.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace nprt::preprocess::detail {

class TextLines {
public:
  TextLines(std::string_view text, std::string file, bool hashComments)
      : text_(text), file_(std::move(file)), hashComments_(hashComments) {}

  /// Advances to the next line holding at least one token; false at the end of the text.
  bool next() {
    while (pos_ < text_.size()) {
      std::size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++lineNo_;
      if (hashComments_) {
        if (std::size_t c = line.find('#'); c != std::string_view::npos) line = line.substr(0, c);
      }
      split(line);
      if (!tokens_.empty()) return true;
    }
    tokens_.clear();
    return false;
  }

  const std::vector<std::string_view>& tokens() const { return tokens_; }
  std::size_t line() const { return lineNo_; }
  const std::string& file() const { return file_; }
  /// Byte offset of the line after the current one (may pass the end by one).
  std::size_t offset() const { return pos_; }
  /// Bytes not yet read: a bound on how many more lines can follow.
  std::size_t remaining() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

  [[noreturn]] void fail(const std::string& what) const { throw FileError(file_, lineNo_, what); }

  double real(std::size_t i, const char* what) const {
    double v = 0;
    std::string_view t = token(i, what);
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size())
      fail(std::string("expected ") + what + ", found '" + std::string(token(i, what)) + "'");
    if (!std::isfinite(v)) fail(std::string("expected ") + what + " that is finite, found '" + std::string(t) + "'");
    return v;
  }

  std::int64_t integer(std::size_t i, const char* what) const {
    std::int64_t v = 0;
    std::string_view t = token(i, what);
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec == std::errc::result_out_of_range) fail(std::string(what) + " out of range: '" + std::string(t) + "'");
    if (ec != std::errc() || p != t.data() + t.size())
      fail(std::string("expected ") + what + " (an integer), found '" + std::string(token(i, what)) + "'");
    return v;
  }

  std::string_view token(std::size_t i, const char* what) const {
    if (i >= tokens_.size()) fail(std::string("expected ") + what + ", found the end of the line");
    return tokens_[i];
  }

private:
  void split(std::string_view line) {
    tokens_.clear();
    std::size_t i = 0;
    auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
    while (i < line.size()) {
      while (i < line.size() && space(line[i])) ++i;
      std::size_t j = i;
      while (j < line.size() && !space(line[j])) ++j;
      if (j > i) tokens_.push_back(line.substr(i, j - i));
      i = j;
    }
  }

  std::string_view text_;
  std::string file_;
  bool hashComments_;
  std::size_t pos_ = 0;
  std::size_t lineNo_ = 0;
  std::vector<std::string_view> tokens_;
};

} // namespace nprt::preprocess::detail
