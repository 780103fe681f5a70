// Strict reading of the project's TOML data files (studies, claims): every error names the
// file and line, unknown keys are errors (a typo must not silently fall back to a default).
#pragma once

// The fuzz build compiles toml++ header-only with NDEBUG undone (CMakeLists.txt); its own
// internal assertions stay compiled out there, as they are in Debian's library (docs/fuzzing.md).
#if defined(OBSVERIFY_TOML_NO_ASSERT) && !defined(TOML_ASSERT)
#define TOML_ASSERT(expr) static_cast<void>(0)
#endif
#include <toml++/toml.h>

#include <initializer_list>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace obsverify {

// A malformed data file; what() is one line "path:line: problem".
class DataFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TomlReader {
 public:
  // Parses the file; throws DataFileError on an unreadable file or a syntax error.
  explicit TomlReader(std::string path);

  const std::string& path() const { return path_; }
  const toml::table& root() const { return root_; }

  [[noreturn]] void Fail(const toml::node* at, const std::string& what) const;
  [[noreturn]] void Fail(const toml::source_region& at, const std::string& what) const;

  // Unknown keys in `t` are an error naming `context` and the allowed keys.
  void AllowOnly(const toml::table& t, std::span<const std::string_view> keys,
                 std::string_view context) const;
  void AllowOnly(const toml::table& t, std::initializer_list<std::string_view> keys,
                 std::string_view context) const {
    AllowOnly(t, std::span<const std::string_view>(keys.begin(), keys.size()), context);
  }

  // Refuses a string value holding a control character (studies/spec/user_text.h), at the
  // value's line and naming `key`: titles, labels and notes reach plots and terminals. With
  // `allow_layout` (an expression, which may span lines) tab, LF and CR are allowed.
  void CheckText(const toml::node& at, std::string_view value, std::string_view key,
                 std::string_view ctx, bool allow_layout = false) const;

  const toml::table* Table(const toml::table& t, std::string_view key, std::string_view ctx,
                           bool required) const;
  // A string value, checked by CheckText.
  std::optional<std::string> String(const toml::table& t, std::string_view key,
                                    std::string_view ctx, bool required = false,
                                    bool allow_layout = false) const;
  std::optional<double> Number(const toml::table& t, std::string_view key, std::string_view ctx,
                               bool required = false) const;
  std::optional<int> Integer(const toml::table& t, std::string_view key,
                             std::string_view ctx) const;
  std::optional<bool> Bool(const toml::table& t, std::string_view key, std::string_view ctx) const;
  std::optional<std::pair<double, double>> Pair(const toml::table& t, std::string_view key,
                                                std::string_view ctx) const;
  // [[name]] array of tables; empty when absent.
  std::vector<const toml::table*> Tables(const toml::table& t, std::string_view key) const;

 private:
  std::string path_;
  toml::table root_;
};

}  // namespace obsverify
