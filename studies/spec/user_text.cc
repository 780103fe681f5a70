#include "studies/spec/user_text.h"

#include <fmt/format.h>

namespace obsverify {
namespace {

// A C1 control is the two bytes C2 80 .. C2 9F in UTF-8.
bool IsC1(std::string_view s, std::size_t i) {
  return i + 1 < s.size() && static_cast<unsigned char>(s[i]) == 0xC2 &&
         static_cast<unsigned char>(s[i + 1]) >= 0x80 &&
         static_cast<unsigned char>(s[i + 1]) <= 0x9F;
}

bool IsC0OrDel(unsigned char c) { return c < 0x20 || c == 0x7F; }

}  // namespace

std::size_t FindControlCharacter(std::string_view s, bool allow_layout) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (allow_layout && (c == '\t' || c == '\n' || c == '\r')) continue;
    if (IsC0OrDel(c) || IsC1(s, i)) return i;
  }
  return std::string_view::npos;
}

std::string EscapeControlCharacters(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (IsC0OrDel(c)) {
      out += fmt::format("\\x{:02x}", c);
    } else if (IsC1(s, i)) {
      out += fmt::format("\\u{:04x}", static_cast<unsigned char>(s[i + 1]));
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string EchoText(std::string_view s) {
  std::size_t chars = 0, end = 0;
  while (end < s.size() && chars < kMaxEchoedChars) {
    ++end;  // past the lead byte, then past its continuation bytes
    while (end < s.size() && (static_cast<unsigned char>(s[end]) & 0xC0) == 0x80) ++end;
    ++chars;
  }
  std::string out = EscapeControlCharacters(s.substr(0, end));
  if (end < s.size()) out += "...";
  return out;
}

}  // namespace obsverify
