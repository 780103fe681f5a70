// A check of a TOML file's text before toml++ parses it. The Debian build of toml++ (3.3.0)
// reaches an unreachable point on a non-ASCII character outside a string or comment (its
// non-ASCII whitespace test has holes: the 2-byte file "\xcb\x95") and breaks an assumption
// on a table header that does not start with a key ("[#"): undefined behaviour, an abort in
// a build with assertions. Both are errors in TOML 1.0 anyway, which allows non-ASCII only in
// strings and comments and a table header only around a key, so they are refused here first,
// with the line (docs/study_format.md). The same whitespace test runs on string characters in
// two places, found by fuzzing: right after a backslash, or first after a line-ending one, in
// a multi-line basic string, and in a string glued to a bare value (a = 1"...", which toml++
// scans as one value); a non-ASCII character is refused there too. toml++'s other broken
// assumptions (a = [1,}]) are compiled out in Debian's library, which reports a syntax error.
// A key of many dotted parts ([a.a.a...], a.a.a... = 1) makes a table that deep, and toml++
// recurses once per level: 50,000 levels overflow the stack. The depth of every value, counted
// as the parts of its header and of its keys plus the arrays and inline tables around it, is
// bounded here, like toml++'s own bound on nested arrays and inline tables.
#pragma once

#include <string>
#include <string_view>

namespace obsverify {

// Deepest value a study, claims or model file may hold (docs/study_format.md).
inline constexpr long kMaxTomlDepth = 256;

// True when the text is valid UTF-8, has non-ASCII only inside strings and comments, every
// table header starts with a key (or ']', which toml++ reports itself) and no value is deeper
// than kMaxTomlDepth. Otherwise false with
// *line (1-based) and *why set. It does not check the rest of the syntax: toml++ does.
bool CheckTomlText(std::string_view text, long* line, std::string* why);

}  // namespace obsverify
