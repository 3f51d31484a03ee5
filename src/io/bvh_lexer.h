// The BVH reader's tokenizer (bvh.cc): whitespace-separated tokens with their line numbers.
#pragma once

#include <cstddef>
#include <string_view>

namespace keysketch::io::bvh {

struct Token {
  std::string_view text;  // Empty at the end of the input.
  int line = 0;
  bool end() const { return text.empty(); }
};

// Splits text into whitespace-separated tokens; '{' and '}' are tokens of their own even when glued to a word.
// Counts lines for LF, CRLF and lone CR endings alike.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {}

  // At the end of the input the token is empty and its line is that of the last real token, so "truncated"
  // messages point at the last line with content rather than past it.
  Token Next() {
    SkipSpace(/*stop_at_newline=*/false);
    if (pos_ >= text_.size()) return Token{{}, last_line_};
    Token token{{}, line_};
    const size_t start = pos_;
    if (text_[pos_] == '{' || text_[pos_] == '}') {
      ++pos_;
    } else {
      while (pos_ < text_.size() && !IsSpace(text_[pos_]) && text_[pos_] != '{' && text_[pos_] != '}') ++pos_;
    }
    token.text = text_.substr(start, pos_ - start);
    last_line_ = line_;
    return token;
  }

  Token Peek() {
    const size_t pos = pos_;
    const int line = line_;
    const int last_line = last_line_;
    Token token = Next();
    pos_ = pos;
    line_ = line;
    last_line_ = last_line;
    return token;
  }

  // True when only blanks are left before the next line break (or the end of the input); consumes those blanks.
  bool AtLineEnd() {
    SkipSpace(/*stop_at_newline=*/true);
    return pos_ >= text_.size() || text_[pos_] == '\n' || text_[pos_] == '\r';
  }

  // Skips blanks and line breaks; true if anything but whitespace is left.
  bool SkipToToken() {
    SkipSpace(/*stop_at_newline=*/false);
    return pos_ < text_.size();
  }

  int line() const { return line_; }
  int last_line() const { return last_line_; }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

  void SkipSpace(bool stop_at_newline) {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      const char c = text_[pos_];
      if (c == '\n' || c == '\r') {
        if (stop_at_newline) return;
        // CRLF counts once: the LF does the counting.
        if (!(c == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n')) ++line_;
      }
      ++pos_;
    }
  }

  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;
  int last_line_ = 1;
};

}  // namespace keysketch::io::bvh
