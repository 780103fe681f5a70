#include "studies/spec/toml_reader.h"

#include <fmt/format.h>

#include <cmath>

#include "io/input_file.h"
#include "io/toml_text.h"
#include "studies/spec/user_text.h"

namespace obsverify {

TomlReader::TomlReader(std::string path) : path_(std::move(path)) {
  std::string text;
  try {
    text = ReadInputFile(path_, kMaxTomlFileBytes);
  } catch (const InputFileError& e) {
    throw DataFileError(EscapeControlCharacters(e.what()));
  }
  long line = 0;
  std::string why;
  if (!CheckTomlText(text, &line, &why))
    throw DataFileError(EscapeControlCharacters(path_ + ":" + std::to_string(line) +
                                                ": TOML syntax error: " + why));
  try {
    root_ = toml::parse(text, path_);
  } catch (const toml::parse_error& e) {
    std::string what(e.description());
    for (char& c : what)
      if (c == '\n') c = ' ';
    throw DataFileError(EscapeControlCharacters(
        path_ + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error: " + what));
  }
}

void TomlReader::Fail(const toml::node* at, const std::string& what) const {
  if (at == nullptr) Fail(toml::source_region{}, what);
  Fail(at->source(), what);
}

// The message may repeat a key or value of the file (and the path may hold anything): it
// reaches a terminal with its control characters escaped.
void TomlReader::Fail(const toml::source_region& at, const std::string& what) const {
  const std::string line = at.begin.line == 0 ? "" : ":" + std::to_string(at.begin.line);
  throw DataFileError(EscapeControlCharacters(path_ + line + ": " + what));
}

void TomlReader::CheckText(const toml::node& at, std::string_view value, std::string_view key,
                           std::string_view ctx, bool allow_layout) const {
  const std::size_t i = FindControlCharacter(value, allow_layout);
  if (i == std::string_view::npos) return;
  const auto c = static_cast<unsigned char>(value[i]);
  const unsigned code = c == 0xC2 ? static_cast<unsigned char>(value[i + 1]) : c;
  Fail(&at, std::string(ctx) + ": '" + std::string(key) + "' holds the control character U+" +
                fmt::format("{:04X}", code) +
                (allow_layout ? "" : "; text is one line of printable characters"));
}

void TomlReader::AllowOnly(const toml::table& t, std::span<const std::string_view> keys,
                           std::string_view context) const {
  for (auto&& [k, v] : t) {
    bool ok = false;
    for (std::string_view a : keys) ok |= (k.str() == a);
    if (ok) continue;
    std::string allowed;
    for (std::string_view a : keys) allowed += (allowed.empty() ? "" : ", ") + std::string(a);
    Fail(k.source(), std::string(context) + ": unknown key '" + EchoText(k.str()) +
                         "' (allowed: " + allowed + ")");
  }
}

const toml::table* TomlReader::Table(const toml::table& t, std::string_view key,
                                     std::string_view ctx, bool required) const {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (required) Fail(&t, std::string(ctx) + ": missing table '" + std::string(key) + "'");
    return nullptr;
  }
  if (!n->is_table()) Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be a table");
  return n->as_table();
}

std::optional<std::string> TomlReader::String(const toml::table& t, std::string_view key,
                                              std::string_view ctx, bool required,
                                              bool allow_layout) const {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (required) Fail(&t, std::string(ctx) + ": missing key '" + std::string(key) + "'");
    return std::nullopt;
  }
  if (!n->is_string()) Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be a string");
  const std::string_view value = *n->value<std::string_view>();
  CheckText(*n, value, key, ctx, allow_layout);
  return std::string(value);
}

std::optional<double> TomlReader::Number(const toml::table& t, std::string_view key,
                                         std::string_view ctx, bool required) const {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (required) Fail(&t, std::string(ctx) + ": missing key '" + std::string(key) + "'");
    return std::nullopt;
  }
  if (!(n->is_floating_point() || n->is_integer()))
    Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be a number");
  // An integer past 2^53 has no exact double, so toml++'s value<double>() is empty for it: it
  // is read as the nearest double instead.
  const double v =
      n->is_integer() ? static_cast<double>(*n->value<int64_t>()) : *n->value<double>();
  if (!std::isfinite(v)) Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be finite");
  return v;
}

std::optional<int> TomlReader::Integer(const toml::table& t, std::string_view key,
                                       std::string_view ctx) const {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  if (!n->is_integer())
    Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be an integer");
  const int64_t v = *n->value<int64_t>();
  if (v < 0 || v > 1'000'000)
    Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be in [0, 1000000]");
  return static_cast<int>(v);
}

std::optional<bool> TomlReader::Bool(const toml::table& t, std::string_view key,
                                     std::string_view ctx) const {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  if (!n->is_boolean())
    Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be true or false");
  return *n->value<bool>();
}

std::optional<std::pair<double, double>> TomlReader::Pair(const toml::table& t,
                                                          std::string_view key,
                                                          std::string_view ctx) const {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const toml::array* a = n->as_array();
  auto bad = [&] {
    Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be two finite numbers [a, b]");
  };
  if (a == nullptr || a->size() != 2) bad();
  std::optional<double> x = (*a)[0].value<double>(), y = (*a)[1].value<double>();
  if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y)) bad();
  return std::pair{*x, *y};
}

std::vector<const toml::table*> TomlReader::Tables(const toml::table& t,
                                                   std::string_view key) const {
  std::vector<const toml::table*> out;
  const toml::node* n = t.get(key);
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables())
    Fail(n, "'" + std::string(key) + "' must be an array of tables ([[" + std::string(key) + "]])");
  for (const toml::node& e : *a) out.push_back(e.as_table());
  return out;
}

}  // namespace obsverify
