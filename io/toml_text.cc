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

}  // namespace

bool CheckTomlText(std::string_view text, long* line, std::string* why) {
  long ln = 1;
  auto fail = [&](const char* what) {
    *line = ln;
    *why = what;
    return false;
  };
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = Utf8Length(text, i);
    if (n == 0) return fail("not valid UTF-8");
    if (text[i] == '\n') ++ln;
    i += n;
  }

  enum class State { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral };
  State state = State::kCode;
  ln = 1;
  std::string open;        // the '[' and '{' open in the current value, innermost last
  bool in_value = false;   // after the '=' of a key/value pair, until its line ends
  bool line_start = true;  // only whitespace so far on this line (outside a value)
  // toml++ reads a value that does not start with a quote, '[' or '{' by scanning ahead to the
  // next value terminator (whitespace, ']', '}', ',', '#') and asks its whitespace test about
  // every character it passes, also inside a string glued to that value (a = 1"..."; the claims
  // fuzzer found a = -id("""\xc3\xa9"""). bare: in such a run; scanned: the open string is.
  bool bare = false;
  bool scanned = false;
  bool key_pos = false;  // in an inline table, before the '=' of a pair
  auto inline_key = [&] { return !open.empty() && open.back() == '{' && key_pos; };
  auto check_scanned = [&](char ch) {
    return !(scanned && static_cast<unsigned char>(ch) >= 0x80);
  };
  constexpr const char* kScanned =
      "a non-ASCII character in a string glued to a bare value (toml++ scans it as the value)";
  std::size_t i = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // a byte order mark is allowed
  auto at = [&](std::string_view s) { return text.substr(i, s.size()) == s; };
  DepthCount depth;
  const std::string deep = "keys, tables and arrays nested deeper than " +
                           std::to_string(kMaxTomlDepth) +
                           " levels (each part of a dotted key is a level)";
  auto too_deep = [&] {
    *line = ln;
    *why = deep;
    return false;
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++ln;
      if (state == State::kComment || state == State::kBasic || state == State::kLiteral)
        state = State::kCode;  // (an open single-line string is toml++'s error to report)
      if (state == State::kCode) bare = false;
      if (state == State::kCode && open.empty()) {
        in_value = false;
        line_start = true;
      }
      ++i;
      continue;
    }
    switch (state) {
      case State::kComment:
        break;
      case State::kBasic:
        if (!check_scanned(c)) return fail(kScanned);
        if (c == '\\') {
          if (i + 1 < text.size() && text[i + 1] != '\n') ++i;
        } else if (c == '"') {
          state = State::kCode;
        }
        break;
      case State::kLiteral:
        if (!check_scanned(c)) return fail(kScanned);
        if (c == '\'') state = State::kCode;
        break;
      case State::kMultiBasic:
        if (!check_scanned(c)) return fail(kScanned);
        if (c == '\\') {
          // toml++ asks its whitespace test about the character after a backslash and, after
          // a line-ending backslash, about each one up to the first that is not whitespace: a
          // non-ASCII character there reaches the test's holes (undefined behaviour, found by
          // the claims fuzzer). After a backslash it is a bad escape anyway.
          auto is_space = [&](std::size_t j) {
            return text[j] == ' ' || text[j] == '\t' || text[j] == '\r' || text[j] == '\n';
          };
          std::size_t j = i + 1;
          if (j < text.size() && static_cast<unsigned char>(text[j]) >= 0x80)
            return fail("a non-ASCII character after a backslash in a multi-line string");
          if (j < text.size() && is_space(j)) {
            for (; j < text.size() && is_space(j); ++j)
              if (text[j] == '\n') ++ln;
            if (j < text.size() && static_cast<unsigned char>(text[j]) >= 0x80)
              return fail(
                  "a non-ASCII character first after a line-ending backslash in a multi-line "
                  "string");
            i = j;
            continue;
          }
          if (j < text.size()) ++i;
        } else if (at("\"\"\"")) {
          // Up to two more quotes belong to the content: """a""""" is a"".
          i += 3;
          for (int k = 0; k < 2 && i < text.size() && text[i] == '"'; ++k) ++i;
          state = State::kCode;
          continue;
        }
        break;
      case State::kMultiLiteral:
        if (!check_scanned(c)) return fail(kScanned);
        if (at("'''")) {
          i += 3;
          for (int k = 0; k < 2 && i < text.size() && text[i] == '\''; ++k) ++i;
          state = State::kCode;
          continue;
        }
        break;
      case State::kCode: {
        if (static_cast<unsigned char>(c) >= 0x80)
          return fail("a non-ASCII character outside a string or comment");
        const bool first = line_start && c != ' ' && c != '\t' && c != '\r';
        if (first) line_start = false;
        if (first && c == '[' && !in_value) {
          // A table header, [key] or [[key]]: a key must follow.
          std::size_t j = i + 1;
          while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
          if (j == i + 1 && j < text.size() && text[j] == '[') {
            ++j;
            while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
          }
          if (j < text.size() && !IsKeyStart(text[j]) && text[j] != ']')
            return fail("a table header must start with a key");
          depth.in_header = true;
          depth.array_header = j > i + 1 && text[i + 1] == '[';
          depth.key = 1;
          i = j;
          continue;
        }
        if (first && !in_value && c != '#') depth.key = depth.header + 1;  // a key/value pair
        if (c == '.' && (depth.in_header || (!in_value && open.empty()) || inline_key())) {
          if (++depth.key > kMaxTomlDepth) return too_deep();
        } else if (c == ']' && depth.in_header) {
          depth.in_header = false;
          depth.header = depth.key + (depth.array_header ? 1 : 0);
          if (depth.header > kMaxTomlDepth) return too_deep();
        }
        if (c == '"' || c == '\'') scanned = in_value && bare && !inline_key();
        if (c == ' ' || c == '\t' || c == '\r' || c == '#' || c == ',' || c == ']' || c == '}')
          bare = false;
        if (c == '#') {
          state = State::kComment;
        } else if (c == '"') {
          state = at("\"\"\"") ? State::kMultiBasic : State::kBasic;
          if (state == State::kMultiBasic) i += 2;
        } else if (c == '\'') {
          state = at("'''") ? State::kMultiLiteral : State::kLiteral;
          if (state == State::kMultiLiteral) i += 2;
        } else if (c == '=') {
          if (!in_value && open.empty()) {
            in_value = true;
            bare = false;
            depth.element = depth.key;
          } else if (inline_key()) {
            key_pos = false;
            bare = false;
            depth.element = depth.key;
          }
          // (otherwise it is part of a bare value, and so are '[' and '{' below)
        } else if (in_value && !bare && (c == '[' || c == '{')) {
          open.push_back(c);
          key_pos = c == '{';
          depth.at.push_back(depth.element);
          (c == '{' ? depth.key : depth.element) = depth.element + 1;
          if (depth.Over()) return too_deep();
        } else if (in_value && (c == ']' || c == '}') && !open.empty()) {
          open.pop_back();
          depth.at.pop_back();
          key_pos = false;
        } else if (c == ',') {
          key_pos = !open.empty() && open.back() == '{';
          if (!depth.at.empty()) (key_pos ? depth.key : depth.element) = depth.at.back() + 1;
        } else if (c != ' ' && c != '\t' && c != '\r' && c != '[' && c != '{' && c != ']' &&
                   c != '}') {
          bare = true;
        }
        break;
      }
    }
    ++i;
  }
  return true;
}

}  // namespace obsverify
