#include "io/toml_text.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace obsverify {
namespace {

// Length of the UTF-8 sequence at s[i], or 0 if it is not a valid one (overlong forms,
// surrogates and code points past U+10FFFF are invalid, as in RFC 3629).
std::size_t Utf8Length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  std::size_t n = 0;
  std::uint32_t cp = 0;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
    cp = c & 0x1F;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    cp = c & 0x0F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    cp = c & 0x07;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(k) & 0x3F);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000) || cp > 0x10FFFF ||
      (cp >= 0xD800 && cp <= 0xDFFF))
    return 0;
  return n;
}

// The depth of the key or value being read (kMaxTomlDepth): one per part of the table
// header, one more for an array of tables, one per part of a dotted key, one per array or
// inline table the value is in.
struct DepthCount {
  long header = 0;       // of the last table header
  long key = 0;          // of the key being read, its parts so far
  long element = 0;      // of the next element of the innermost open array
  std::vector<long> at;  // of each open '[' or '{' of the value, innermost last
  bool in_header = false;
  bool array_header = false;
  bool Over() const { return key > kMaxTomlDepth || element > kMaxTomlDepth; }
};

bool IsKeyStart(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '"' || c == '\'';
}

// Every byte of the text is part of a valid UTF-8 sequence; else false with the line.
bool CheckUtf8(std::string_view text, long* line, std::string* why) {
  long ln = 1;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = Utf8Length(text, i);
    if (n == 0) {
      *line = ln;
      *why = "not valid UTF-8";
      return false;
    }
    if (text[i] == '\n') ++ln;
    i += n;
  }
  return true;
}

bool IsAscii(char c) { return static_cast<unsigned char>(c) < 0x80; }

constexpr const char* kScanned =
    "a non-ASCII character in a string glued to a bare value (toml++ scans it as the value)";

// One pass over the text, tracking whether it is in code, a comment or one of the four kinds
// of string, and within code the depth of the key or value being read.
class TomlTextScanner {
 public:
  TomlTextScanner(std::string_view text, long* line, std::string* why)
      : text_(text), line_(line), why_(why) {}

  // True when the text passes every check; else false with *line_ and *why_ set.
  bool Run() {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") i_ = 3;  // a byte order mark is allowed
    while (i_ < text_.size()) {
      const char c = text_[i_];
      const Step step = c == '\n' ? NewLine() : InState(c);
      if (step == Step::kRefused) return false;
      if (step == Step::kNext) ++i_;
    }
    return true;
  }

 private:
  enum class State { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral };
  // After a step: go on to the next character, go on where the step has moved i_, or stop with
  // the text refused (*line_ and *why_ set).
  enum class Step { kNext, kMoved, kRefused };

  Step Refuse(const char* what) {
    *line_ = ln_;
    *why_ = what;
    return Step::kRefused;
  }
  Step TooDeep() {
    *line_ = ln_;
    *why_ = "keys, tables and arrays nested deeper than " + std::to_string(kMaxTomlDepth) +
            " levels (each part of a dotted key is a level)";
    return Step::kRefused;
  }
  bool At(std::string_view s) const { return text_.substr(i_, s.size()) == s; }
  bool InlineKey() const { return !open_.empty() && open_.back() == '{' && key_pos_; }
  bool ScannedOk(char c) const { return !(scanned_ && !IsAscii(c)); }

  // A line ends a comment and (as an error toml++ reports) a single-line string, and outside
  // brackets it ends the value.
  Step NewLine() {
    ++ln_;
    if (state_ == State::kComment || state_ == State::kBasic || state_ == State::kLiteral)
      state_ = State::kCode;  // (an open single-line string is toml++'s error to report)
    if (state_ == State::kCode) bare_ = false;
    if (state_ == State::kCode && open_.empty()) {
      in_value_ = false;
      line_start_ = true;
    }
    return Step::kNext;
  }

  // One character in the state the scanner is in.
  Step InState(char c) {
    switch (state_) {
      case State::kComment:
        return Step::kNext;
      case State::kBasic:
        if (!ScannedOk(c)) return Refuse(kScanned);
        if (c == '\\') {
          if (i_ + 1 < text_.size() && text_[i_ + 1] != '\n') ++i_;
        } else if (c == '"') {
          state_ = State::kCode;
        }
        return Step::kNext;
      case State::kLiteral:
        if (!ScannedOk(c)) return Refuse(kScanned);
        if (c == '\'') state_ = State::kCode;
        return Step::kNext;
      case State::kMultiBasic:
        return InMultiBasic(c);
      case State::kMultiLiteral:
        if (!ScannedOk(c)) return Refuse(kScanned);
        return At("'''") ? CloseMultiLine('\'') : Step::kNext;
      case State::kCode:
        return InCode(c);
    }
    return Step::kNext;
  }

  // Past the closing three quotes of a multi-line string; up to two more quotes belong to the
  // content: """a""""" is a"".
  Step CloseMultiLine(char quote) {
    i_ += 3;
    for (int k = 0; k < 2 && i_ < text_.size() && text_[i_] == quote; ++k) ++i_;
    state_ = State::kCode;
    return Step::kMoved;
  }

  // Inside """...""": an escape, the closing quotes, or content.
  Step InMultiBasic(char c) {
    if (!ScannedOk(c)) return Refuse(kScanned);
    if (c == '\\') return AfterBackslash();
    return At("\"\"\"") ? CloseMultiLine('"') : Step::kNext;
  }

  // toml++ asks its whitespace test about the character after a backslash and, after a
  // line-ending backslash, about each one up to the first that is not whitespace: a non-ASCII
  // character there reaches the test's holes (undefined behaviour, found by the claims
  // fuzzer). After a backslash it is a bad escape anyway.
  Step AfterBackslash() {
    auto is_space = [&](std::size_t j) {
      return text_[j] == ' ' || text_[j] == '\t' || text_[j] == '\r' || text_[j] == '\n';
    };
    std::size_t j = i_ + 1;
    if (j < text_.size() && !IsAscii(text_[j]))
      return Refuse("a non-ASCII character after a backslash in a multi-line string");
    if (j < text_.size() && is_space(j)) {
      for (; j < text_.size() && is_space(j); ++j)
        if (text_[j] == '\n') ++ln_;
      if (j < text_.size() && !IsAscii(text_[j]))
        return Refuse(
            "a non-ASCII character first after a line-ending backslash in a multi-line string");
      i_ = j;
      return Step::kMoved;
    }
    if (j < text_.size()) ++i_;
    return Step::kNext;
  }

  // Outside strings and comments: ASCII only, and the depth of the key or value being read.
  Step InCode(char c) {
    if (!IsAscii(c)) return Refuse("a non-ASCII character outside a string or comment");
    const bool first = line_start_ && c != ' ' && c != '\t' && c != '\r';
    if (first) line_start_ = false;
    if (first && c == '[' && !in_value_) return TableHeader();
    if (first && !in_value_ && c != '#') depth_.key = depth_.header + 1;  // a key/value pair
    if (c == '.' && (depth_.in_header || (!in_value_ && open_.empty()) || InlineKey())) {
      if (++depth_.key > kMaxTomlDepth) return TooDeep();
    } else if (c == ']' && depth_.in_header) {
      depth_.in_header = false;
      depth_.header = depth_.key + (depth_.array_header ? 1 : 0);
      if (depth_.header > kMaxTomlDepth) return TooDeep();
    }
    if (c == '"' || c == '\'') scanned_ = in_value_ && bare_ && !InlineKey();
    if (c == ' ' || c == '\t' || c == '\r' || c == '#' || c == ',' || c == ']' || c == '}')
      bare_ = false;
    return Token(c);
  }

  // A table header, [key] or [[key]]: a key must follow.
  Step TableHeader() {
    std::size_t j = i_ + 1;
    while (j < text_.size() && (text_[j] == ' ' || text_[j] == '\t')) ++j;
    if (j == i_ + 1 && j < text_.size() && text_[j] == '[') {
      ++j;
      while (j < text_.size() && (text_[j] == ' ' || text_[j] == '\t')) ++j;
    }
    if (j < text_.size() && !IsKeyStart(text_[j]) && text_[j] != ']')
      return Refuse("a table header must start with a key");
    depth_.in_header = true;
    depth_.array_header = j > i_ + 1 && text_[i_ + 1] == '[';
    depth_.key = 1;
    i_ = j;
    return Step::kMoved;
  }

  // What a character of code starts or ends: a comment, a string, a value, an array or inline
  // table, an element; anything else is part of a bare value.
  Step Token(char c) {
    if (c == '#') {
      state_ = State::kComment;
    } else if (c == '"') {
      state_ = At("\"\"\"") ? State::kMultiBasic : State::kBasic;
      if (state_ == State::kMultiBasic) i_ += 2;
    } else if (c == '\'') {
      state_ = At("'''") ? State::kMultiLiteral : State::kLiteral;
      if (state_ == State::kMultiLiteral) i_ += 2;
    } else if (c == '=') {
      if (!in_value_ && open_.empty()) {
        in_value_ = true;
        bare_ = false;
        depth_.element = depth_.key;
      } else if (InlineKey()) {
        key_pos_ = false;
        bare_ = false;
        depth_.element = depth_.key;
      }
      // (otherwise it is part of a bare value, and so are '[' and '{' below)
    } else if (in_value_ && !bare_ && (c == '[' || c == '{')) {
      open_.push_back(c);
      key_pos_ = c == '{';
      depth_.at.push_back(depth_.element);
      (c == '{' ? depth_.key : depth_.element) = depth_.element + 1;
      if (depth_.Over()) return TooDeep();
    } else if (in_value_ && (c == ']' || c == '}') && !open_.empty()) {
      open_.pop_back();
      depth_.at.pop_back();
      key_pos_ = false;
    } else if (c == ',') {
      key_pos_ = !open_.empty() && open_.back() == '{';
      if (!depth_.at.empty()) (key_pos_ ? depth_.key : depth_.element) = depth_.at.back() + 1;
    } else if (c != ' ' && c != '\t' && c != '\r' && c != '[' && c != '{' && c != ']' && c != '}') {
      bare_ = true;
    }
    return Step::kNext;
  }

  std::string_view text_;
  long* line_;
  std::string* why_;
  std::size_t i_ = 0;
  long ln_ = 1;
  State state_ = State::kCode;
  std::string open_;        // the '[' and '{' open in the current value, innermost last
  bool in_value_ = false;   // after the '=' of a key/value pair, until its line ends
  bool line_start_ = true;  // only whitespace so far on this line (outside a value)
  // toml++ reads a value that does not start with a quote, '[' or '{' by scanning ahead to the
  // next value terminator (whitespace, ']', '}', ',', '#') and asks its whitespace test about
  // every character it passes, also inside a string glued to that value (a = 1"..."; the claims
  // fuzzer found a = -id("""\xc3\xa9"""). bare_: in such a run; scanned_: the open string is.
  bool bare_ = false;
  bool scanned_ = false;
  bool key_pos_ = false;  // in an inline table, before the '=' of a pair
  DepthCount depth_;
};

}  // namespace

bool CheckTomlText(std::string_view text, long* line, std::string* why) {
  return CheckUtf8(text, line, why) && TomlTextScanner(text, line, why).Run();
}

}  // namespace obsverify
