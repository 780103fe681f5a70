#include "studies/spec/user_text.h"

#include <fmt/format.h>

namespace obsverify {
std::size_t ControlCharacterBytes(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  if (c < 0x20 || c == 0x7F) return 1;
  // A C1 control is the two bytes C2 80 .. C2 9F in UTF-8.
  if (c == 0xC2 && i + 1 < s.size()) {
    const auto next = static_cast<unsigned char>(s[i + 1]);
    if (next >= 0x80 && next <= 0x9F) return 2;
  }
  return 0;
}

std::size_t FindControlCharacter(std::string_view s, bool allow_layout) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (allow_layout && (c == '\t' || c == '\n' || c == '\r')) continue;
    if (ControlCharacterBytes(s, i) > 0) return i;
  }
  return std::string_view::npos;
}

std::string EscapeControlCharacters(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::size_t n = ControlCharacterBytes(s, i);
    if (n == 0) {
      out += s[i];
    } else {
      // C0 and DEL as \xNN, C1 as \u0080 ... \u009f.
      const auto code = static_cast<unsigned char>(s[i + n - 1]);
      out += n == 1 ? fmt::format("\\x{:02x}", code) : fmt::format("\\u{:04x}", code);
      i += n - 1;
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
