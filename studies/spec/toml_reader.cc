#include "studies/spec/toml_reader.h"

#include <cmath>

#include "replay/input_file.h"
#include "studies/spec/toml_text.h"

namespace obsverify {

TomlReader::TomlReader(std::string path) : path_(std::move(path)) {
  std::string text;
  try {
    text = ReadInputFile(path_, kMaxTomlFileBytes);
  } catch (const InputFileError& e) {
    throw DataFileError(e.what());
  }
  long line = 0;
  std::string why;
  if (!CheckTomlText(text, &line, &why))
    throw DataFileError(path_ + ":" + std::to_string(line) + ": TOML syntax error: " + why);
  try {
    root_ = toml::parse(text, path_);
  } catch (const toml::parse_error& e) {
    std::string what(e.description());
    for (char& c : what)
      if (c == '\n') c = ' ';
    throw DataFileError(path_ + ":" + std::to_string(e.source().begin.line) +
                        ": TOML syntax error: " + what);
  }
}

void TomlReader::Fail(const toml::node* at, const std::string& what) const {
  if (at == nullptr) throw DataFileError(path_ + ": " + what);
  Fail(at->source(), what);
}

void TomlReader::Fail(const toml::source_region& at, const std::string& what) const {
  if (at.begin.line == 0) throw DataFileError(path_ + ": " + what);
  throw DataFileError(path_ + ":" + std::to_string(at.begin.line) + ": " + what);
}

void TomlReader::AllowOnly(const toml::table& t, std::span<const std::string_view> keys,
                           std::string_view context) const {
  for (auto&& [k, v] : t) {
    bool ok = false;
    for (std::string_view a : keys) ok |= (k.str() == a);
    if (ok) continue;
    std::string allowed;
    for (std::string_view a : keys) allowed += (allowed.empty() ? "" : ", ") + std::string(a);
    Fail(k.source(), std::string(context) + ": unknown key '" + std::string(k.str()) +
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
                                              std::string_view ctx, bool required) const {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    if (required) Fail(&t, std::string(ctx) + ": missing key '" + std::string(key) + "'");
    return std::nullopt;
  }
  if (!n->is_string()) Fail(n, std::string(ctx) + ": '" + std::string(key) + "' must be a string");
  return std::string(*n->value<std::string_view>());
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
  const double v = *n->value<double>();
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
