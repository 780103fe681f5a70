// Text from a study or claims file on its way to a plot script or a terminal. Such a file is
// data: no character of it may end a gnuplot string, start a new command or move the cursor.
// The readers refuse control characters in string values at load time (docs/study_format.md);
// what is echoed anyway (keys, values in error messages) is escaped and shortened here.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace obsverify {

// The most characters of one key or value an error message repeats; a longer one is cut and
// ends in "...", so a 3 MB key gives a one-line error of normal length.
inline constexpr std::size_t kMaxEchoedChars = 64;

// The length in bytes of the control character that starts at s[i] (U+0000-U+001F and U+007F:
// 1; the C1 range U+0080-U+009F: 2), or 0 when none does.
std::size_t ControlCharacterBytes(std::string_view s, std::size_t i);

// Offset of the first control character in `s` (U+0000-U+001F, U+007F and the C1 range
// U+0080-U+009F), or npos. With `allow_layout` tab, line feed and carriage return are allowed.
std::size_t FindControlCharacter(std::string_view s, bool allow_layout = false);

// `s` with every control character written as \xNN (C1 characters as \u0080 ... \u009f).
std::string EscapeControlCharacters(std::string_view s);

// `s` escaped and cut to kMaxEchoedChars characters (UTF-8 code points) with "...".
std::string EchoText(std::string_view s);

}  // namespace obsverify
