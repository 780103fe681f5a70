#include "models/model_file.h"

// As in studies/spec/toml_reader.h: the fuzz build compiles toml++ header-only with its
// internal assertions compiled out, as they are in Debian's library (docs/fuzzing.md).
#if defined(OBSVERIFY_TOML_NO_ASSERT) && !defined(TOML_ASSERT)
#define TOML_ASSERT(expr) static_cast<void>(0)
#endif
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <span>
#include <stdexcept>
#include <utility>

#include "io/input_file.h"
#include "io/toml_text.h"
#include "models/expression_compiler.h"
#include "models/expression_parser.h"

namespace obsverify {
namespace {

// The most characters of an expression or key an error message repeats.
constexpr std::size_t kMaxQuotedChars = 100;

// `s` with control characters as \xNN (C1 as \u00NN) and cut to kMaxQuotedChars code points.
std::string Echo(std::string_view s, std::size_t max_chars = kMaxQuotedChars) {
  std::string out;
  std::size_t chars = 0, i = 0;
  for (; i < s.size() && chars < max_chars; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    const bool c1 = c == 0xC2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) >= 0x80 &&
                    static_cast<unsigned char>(s[i + 1]) <= 0x9F;
    char buf[8];
    if (c < 0x20 || c == 0x7F) {
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else if (c1) {
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(s[++i]));
      out += buf;
    } else {
      out += s[i];
      if ((c & 0xC0) == 0x80) continue;  // a continuation byte: same code point
    }
    ++chars;
  }
  while (i < s.size() && (static_cast<unsigned char>(s[i]) & 0xC0) == 0x80) out += s[i++];
  if (i < s.size()) out += "...";
  return out;
}

// The shortest text that reads back as `v`.
std::string Format(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

struct LoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

bool IsIdentifier(std::string_view s) {
  if (s.empty()) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    if (!letter && !(i > 0 && c >= '0' && c <= '9')) return false;
  }
  return true;
}

// A table's entries in the file's order: toml++ iterates them sorted by key.
std::vector<std::pair<const toml::key*, const toml::node*>> InFileOrder(const toml::table& t) {
  std::vector<std::pair<const toml::key*, const toml::node*>> entries;
  for (auto&& [k, v] : t) entries.emplace_back(&k, &v);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& x, const auto& y) {
    const toml::source_position a = x.first->source().begin, b = y.first->source().begin;
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  return entries;
}

// One expression of the file before compilation: its text, where it was, what it is.
struct Source {
  std::string text;
  std::string where;  // "equation x2"
  long line = 0;
  ExprTree tree;
};

class Loader {
 public:
  explicit Loader(std::string source) : source_(std::move(source)) {}
  std::shared_ptr<ModelFile> Load(const toml::table& root);

 private:
  [[noreturn]] void Fail(long line, const std::string& what) const {
    throw LoadError(source_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
  }
  [[noreturn]] void Fail(const toml::node& at, const std::string& what) const {
    Fail(static_cast<long>(at.source().begin.line), what);
  }
  [[noreturn]] void FailIn(const Source& s, const std::string& what) const {
    Fail(s.line, s.where + ": " + what + " in '" + Echo(s.text) + "'");
  }

  const toml::table* Table(const toml::table& root, std::string_view key, bool required);
  void AllowOnly(const toml::table& t, std::initializer_list<std::string_view> keys,
                 std::string_view context);
  std::string String(const toml::node& n, std::string_view what);
  std::optional<std::string> OptString(const toml::table& t, std::string_view key,
                                       std::string_view context);
  double Number(const toml::node& n, std::string_view what);
  void Name(const toml::key& key, std::string_view what);
  Source Expression(const toml::node& n, std::string where);
  template <typename T>
  void Limit(const std::vector<T>& v, int limit, const toml::node& at, std::string_view what,
             std::string_view constant);

  void ReadModel(const toml::table& t);
  void ReadParameters(const toml::table& t);
  void ReadStates(const toml::table& t);
  void ReadOutputs(const toml::table& t);
  void ReadEquations(const toml::table& t);
  void ReadMetrics(const toml::table& t);
  void Compile(const toml::table& equations);
  std::vector<int> OutputOrder();
  void MarkDynamics(const Source& s, std::vector<bool>* dynamics) const;
  int CompileOne(ExpressionCompiler* compiler, Source* s, bool dynamics);
  void CompileInvariant(ExpressionCompiler* compiler);
  void ReadSliding(const toml::table& t);
  void StatesOf(const Source& s, std::vector<bool>* states, std::vector<bool>* seen) const;

  std::string source_;
  std::shared_ptr<ModelFile> file_ = std::make_shared<ModelFile>();
  std::map<std::string, std::string, std::less<>> names_;  // every name and what it is
  std::vector<Source> outputs_, equations_, metrics_;
  std::vector<long> state_lines_;
  std::map<std::string, int, std::less<>> slots_;  // the symbols compiled so far
  std::map<std::string, int, std::less<>> output_index_;
  int OutputIndex(std::string_view name) const {
    const auto it = output_index_.find(name);
    return it == output_index_.end() ? -1 : it->second;
  }
  std::optional<Source> invariant_;
};

const toml::table* Loader::Table(const toml::table& root, std::string_view key, bool required) {
  const toml::node* n = root.get(key);
  if (n == nullptr) {
    if (required) Fail(0, "missing table [" + std::string(key) + "]");
    return nullptr;
  }
  if (!n->is_table())
    Fail(*n, "'" + std::string(key) + "' must be a table [" + std::string(key) + "]");
  return n->as_table();
}

void Loader::AllowOnly(const toml::table& t, std::initializer_list<std::string_view> keys,
                       std::string_view context) {
  for (const auto& [key, value] : InFileOrder(t)) {
    const toml::key& k = *key;
    bool ok = false;
    for (std::string_view a : keys) ok |= k.str() == a;
    if (ok) continue;
    std::string allowed;
    for (std::string_view a : keys) allowed += (allowed.empty() ? "" : ", ") + std::string(a);
    Fail(static_cast<long>(k.source().begin.line),
         std::string(context) + ": unknown key '" + Echo(k.str()) + "' (allowed: " + allowed + ")");
  }
}

std::string Loader::String(const toml::node& n, std::string_view what) {
  if (!n.is_string()) Fail(n, std::string(what) + " must be a string");
  return std::string(*n.value<std::string_view>());
}

std::optional<std::string> Loader::OptString(const toml::table& t, std::string_view key,
                                             std::string_view context) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  std::string s = String(*n, std::string(context) + ": '" + std::string(key) + "'");
  for (unsigned char c : s)
    if (c < 0x20 || c == 0x7F)
      Fail(*n, std::string(context) + ": '" + std::string(key) + "' holds a control character");
  return s;
}

double Loader::Number(const toml::node& n, std::string_view what) {
  if (!n.is_number()) Fail(n, std::string(what) + " must be a number");
  // toml++ gives no double for an integer beyond 2^53; such an integer is read as the
  // nearest double, as a decimal literal would be.
  const double v =
      n.is_integer() ? static_cast<double>(*n.value<std::int64_t>()) : *n.value<double>();
  if (!std::isfinite(v))
    Fail(n, std::string(what) + " must be finite, not " + (std::isnan(v) ? "nan" : "inf"));
  return v;
}

// A parameter, state, output or metric name: an identifier, not a word of the language and
// not taken.
void Loader::Name(const toml::key& key, std::string_view what) {
  const long line = static_cast<long>(key.source().begin.line);
  const std::string_view name = key.str();
  if (!IsIdentifier(name))
    Fail(line, std::string(what) + " '" + Echo(name) +
                   "': a name is letters, digits and '_', not starting with a digit");
  if (name == "t" || name == "pi" || FunctionArity(name) > 0)
    Fail(line, std::string(what) + " '" + std::string(name) +
                   "': the name is reserved (t, pi and the functions)");  // a short word
  const auto it = names_.find(name);
  if (it != names_.end())
    Fail(line, std::string(what) + " '" + Echo(name) + "': the name is already a " + it->second);
  names_.emplace(std::string(name), std::string(what));
}

Source Loader::Expression(const toml::node& n, std::string where) {
  Source s;
  s.where = std::move(where);
  s.line = static_cast<long>(n.source().begin.line);
  s.text = String(n, s.where);
  std::string error;
  if (!ParseExpression(s.text, &s.tree, &error)) FailIn(s, error);
  return s;
}

template <typename T>
void Loader::Limit(const std::vector<T>& v, int limit, const toml::node& at, std::string_view what,
                   std::string_view constant) {
  if (static_cast<int>(v.size()) <= limit) return;
  Fail(at, "more " + std::string(what) + " than the limit of " + std::to_string(limit) + " (" +
               std::string(constant) + ")");
}

void Loader::ReadModel(const toml::table& t) {
  AllowOnly(t, {"name", "description", "invariant"}, "[model]");
  const toml::node* name = t.get("name");
  if (name == nullptr) Fail(t, "[model]: missing key 'name'");
  file_->name = String(*name, "[model]: 'name'");
  if (!IsIdentifier(file_->name))
    Fail(*name, "[model]: name '" + Echo(file_->name) +
                    "' must be letters, digits and '_', not starting with a digit");
  file_->description = OptString(t, "description", "[model]").value_or("");
  if (const toml::node* inv = t.get("invariant")) {
    invariant_ = Source{String(*inv, "[model]: 'invariant'"),
                        "invariant",
                        static_cast<long>(inv->source().begin.line),
                        {}};
  }
}

void Loader::ReadParameters(const toml::table& t) {
  for (const auto& [key_in_file, node_in_file] : InFileOrder(t)) {
    const toml::key& key = *key_in_file;
    const toml::node& node = *node_in_file;
    Name(key, "parameter");
    ModelFileParameter p;
    p.name = std::string(key.str());
    const std::string ctx = "parameter " + p.name;
    if (const toml::table* spec = node.as_table()) {
      AllowOnly(*spec, {"value", "unit", "help", "min", "max", "positive"}, ctx);
      const toml::node* value = spec->get("value");
      if (value == nullptr) Fail(*spec, ctx + ": missing key 'value'");
      p.value = Number(*value, ctx + ": 'value'");
      p.unit = OptString(*spec, "unit", ctx).value_or("");
      p.help = OptString(*spec, "help", ctx).value_or("");
      if (const toml::node* n = spec->get("min")) p.min = Number(*n, ctx + ": 'min'");
      if (const toml::node* n = spec->get("max")) p.max = Number(*n, ctx + ": 'max'");
      if (const toml::node* n = spec->get("positive")) {
        if (!n->is_boolean()) Fail(*n, ctx + ": 'positive' must be true or false");
        p.positive = *n->value<bool>();
      }
      if (p.value < p.min)
        Fail(*value, ctx + ": value " + Format(p.value) + " is below its min " + Format(p.min));
      if (p.value > p.max)
        Fail(*value, ctx + ": value " + Format(p.value) + " is above its max " + Format(p.max));
      if (p.positive && !(p.value > 0))
        Fail(*value, ctx + ": value " + Format(p.value) + " is not positive");
    } else {
      p.value = Number(node, ctx);
    }
    file_->parameters.push_back(std::move(p));
    Limit(file_->parameters, kMaxModelParameters, node, "parameters", "kMaxModelParameters");
  }
}

void Loader::ReadStates(const toml::table& t) {
  for (const auto& [key_in_file, node_in_file] : InFileOrder(t)) {
    const toml::key& key = *key_in_file;
    const toml::node& node = *node_in_file;
    Name(key, "state");
    ModelFileState s;
    s.name = std::string(key.str());
    const std::string ctx = "state " + s.name;
    if (const toml::table* spec = node.as_table()) {
      AllowOnly(*spec, {"initial", "unit", "help", "kick"}, ctx);
      const toml::node* initial = spec->get("initial");
      if (initial == nullptr) Fail(*spec, ctx + ": missing key 'initial'");
      s.initial = Number(*initial, ctx + ": 'initial'");
      s.unit = OptString(*spec, "unit", ctx).value_or("");
      s.help = OptString(*spec, "help", ctx).value_or("");
      if (const toml::node* n = spec->get("kick")) {
        if (!n->is_boolean()) Fail(*n, ctx + ": 'kick' must be true or false");
        s.kickable = *n->value<bool>();
      }
    } else {
      s.initial = Number(node, ctx);
    }
    file_->states.push_back(std::move(s));
    state_lines_.push_back(static_cast<long>(key.source().begin.line));
    Limit(file_->states, kMaxModelStates, node, "states", "kMaxModelStates");
  }
  if (file_->states.empty()) Fail(t, "[states]: a model needs at least one state");
}

void Loader::ReadOutputs(const toml::table& t) {
  for (const auto& [key_in_file, node_in_file] : InFileOrder(t)) {
    const toml::key& key = *key_in_file;
    const toml::node& node = *node_in_file;
    Name(key, "output");
    ModelFileOutput o;
    o.name = std::string(key.str());
    const std::string where = "output " + o.name;
    const toml::node* value = &node;
    if (const toml::table* spec = node.as_table()) {
      AllowOnly(*spec, {"value", "unit", "help"}, where);
      value = spec->get("value");
      if (value == nullptr) Fail(*spec, where + ": missing key 'value'");
      o.unit = OptString(*spec, "unit", where).value_or("");
      o.help = OptString(*spec, "help", where).value_or("");
    }
    output_index_.emplace(o.name, static_cast<int>(outputs_.size()));
    outputs_.push_back(Expression(*value, where));
    file_->outputs.push_back(std::move(o));
    Limit(file_->outputs, kMaxModelOutputs, node, "outputs", "kMaxModelOutputs");
  }
}

void Loader::ReadEquations(const toml::table& t) {
  equations_.resize(file_->states.size());
  for (const auto& [key_in_file, node_in_file] : InFileOrder(t)) {
    const toml::key& key = *key_in_file;
    const toml::node& node = *node_in_file;
    std::string_view name = key.str();
    if (name.ends_with('\'')) name.remove_suffix(1);
    const long line = static_cast<long>(key.source().begin.line);
    std::size_t i = 0;
    while (i < file_->states.size() && file_->states[i].name != name) ++i;
    if (i == file_->states.size())
      Fail(line, "equation '" + Echo(key.str()) + "': '" + Echo(name) + "' is not a state");
    if (!equations_[i].where.empty())
      Fail(line, "equation '" + Echo(key.str()) + "': state " + std::string(name) +
                     " already has an equation (line " + std::to_string(equations_[i].line) + ")");
    equations_[i] = Expression(node, "equation " + std::string(name));
  }
  for (std::size_t i = 0; i < file_->states.size(); ++i)
    if (equations_[i].where.empty())
      Fail(state_lines_[i], "state " + file_->states[i].name + " has no equation");
}

void Loader::ReadMetrics(const toml::table& t) {
  for (const auto& [key_in_file, node_in_file] : InFileOrder(t)) {
    const toml::key& key = *key_in_file;
    const toml::node& node = *node_in_file;
    Name(key, "metric");
    ModelFileMetric m;
    m.name = std::string(key.str());
    const std::string where = "metric " + m.name;
    const toml::node* integrand = &node;
    if (const toml::table* spec = node.as_table()) {
      AllowOnly(*spec, {"integrand", "unit", "help"}, where);
      integrand = spec->get("integrand");
      if (integrand == nullptr) Fail(*spec, where + ": missing key 'integrand'");
      m.unit = OptString(*spec, "unit", where).value_or("");
      m.help = OptString(*spec, "help", where).value_or("");
    }
    metrics_.push_back(Expression(*integrand, where));
    file_->metrics.push_back(std::move(m));
    Limit(file_->metrics, kMaxModelMetrics, node, "metrics", "kMaxModelMetrics");
  }
  if (file_->metrics.empty()) Fail(t, "[metrics]: a model needs at least one metric");
}

// Outputs ordered so that each comes after the outputs it reads; a cycle is an error.
std::vector<int> Loader::OutputOrder() {
  const int n = static_cast<int>(outputs_.size());
  auto index = [&](std::string_view name) { return OutputIndex(name); };
  std::vector<int> order, mark(static_cast<std::size_t>(n), 0), stack;  // 1: on the stack
  std::function<void(int)> visit = [&](int i) {
    mark[static_cast<std::size_t>(i)] = 1;
    stack.push_back(i);
    for (const ExprNode& node : outputs_[static_cast<std::size_t>(i)].tree.nodes) {
      const int j = node.kind == ExprKind::kSymbol
                        ? index(ExprName(node, outputs_[static_cast<std::size_t>(i)].text))
                        : -1;
      if (j < 0 || mark[static_cast<std::size_t>(j)] == 2) continue;
      if (mark[static_cast<std::size_t>(j)] == 0) {
        visit(j);
        continue;
      }
      std::string cycle;
      for (auto k = std::find(stack.begin(), stack.end(), j); k != stack.end(); ++k)
        cycle += file_->outputs[static_cast<std::size_t>(*k)].name + " -> ";
      Fail(outputs_[static_cast<std::size_t>(j)].line,
           "output cycle " + cycle + file_->outputs[static_cast<std::size_t>(j)].name);
    }
    stack.pop_back();
    mark[static_cast<std::size_t>(i)] = 2;
    order.push_back(i);
  };
  for (int i = 0; i < n; ++i)
    if (mark[static_cast<std::size_t>(i)] == 0) visit(i);
  return order;
}

// Marks the outputs `s` reads, directly or through other outputs.
void Loader::MarkDynamics(const Source& s, std::vector<bool>* dynamics) const {
  for (const ExprNode& node : s.tree.nodes) {
    if (node.kind != ExprKind::kSymbol) continue;
    const int j = OutputIndex(ExprName(node, s.text));
    if (j < 0 || (*dynamics)[static_cast<std::size_t>(j)]) continue;
    (*dynamics)[static_cast<std::size_t>(j)] = true;
    MarkDynamics(outputs_[static_cast<std::size_t>(j)], dynamics);
  }
}

int Loader::CompileOne(ExpressionCompiler* compiler, Source* s, bool dynamics) {
  const auto lookup = [this](std::string_view name) {
    const auto it = slots_.find(name);
    return it == slots_.end() ? -1 : it->second;
  };
  std::string error;
  const int slot = compiler->Compile(s->tree, s->text, s->where, dynamics, lookup, &error);
  if (slot < 0) FailIn(*s, error);
  return slot;
}

// "lhs = rhs": the one '=' that is not part of <= or >=. Each side is parsed with the other
// blanked out, so that a column in a message is the column in the whole text.
void Loader::CompileInvariant(ExpressionCompiler* compiler) {
  Source& inv = *invariant_;
  std::size_t eq = std::string::npos, count = 0;
  for (std::size_t i = 0; i < inv.text.size(); ++i) {
    if (inv.text[i] != '=' || (i > 0 && (inv.text[i - 1] == '<' || inv.text[i - 1] == '>')))
      continue;
    eq = i;
    ++count;
  }
  if (count != 1) FailIn(inv, "expected one '=' between two expressions, lhs = rhs");
  Source sides[2] = {inv, inv};
  sides[0].text = inv.text.substr(0, eq);
  sides[1].text = std::string(eq + 1, ' ') + inv.text.substr(eq + 1);
  int slot[2];
  for (int k = 0; k < 2; ++k) {
    std::string error;
    if (!ParseExpression(sides[k].text, &sides[k].tree, &error)) FailIn(inv, error);
    sides[k].text = inv.text;  // messages quote the whole invariant
    slot[k] = CompileOne(compiler, &sides[k], false);
  }
  file_->invariant = ModelFileInvariant{inv.text, slot[0], slot[1]};
}

void Loader::Compile(const toml::table& equations) {
  ModelFile& f = *file_;
  f.t_slot = 0;
  slots_.emplace("t", 0);
  int next = 1;
  for (ModelFileState& s : f.states) slots_.emplace(s.name, s.slot = next++);
  for (ModelFileParameter& p : f.parameters) slots_.emplace(p.name, p.slot = next++);
  ExpressionCompiler compiler(next);
  std::vector<bool> dynamics(outputs_.size(), false);
  for (const Source& e : equations_) MarkDynamics(e, &dynamics);
  for (int i : OutputOrder()) {
    const auto k = static_cast<std::size_t>(i);
    f.outputs[k].slot = CompileOne(&compiler, &outputs_[k], dynamics[k]);
    slots_.emplace(f.outputs[k].name, f.outputs[k].slot);
  }
  for (std::size_t i = 0; i < f.states.size(); ++i)
    f.states[i].derivative_slot = CompileOne(&compiler, &equations_[i], true);
  for (std::size_t i = 0; i < f.metrics.size(); ++i)
    f.metrics[i].integrand_slot = CompileOne(&compiler, &metrics_[i], false);
  if (invariant_) CompileInvariant(&compiler);
  int witnesses = 0;
  for (const SwitchSite& s : compiler.sites()) witnesses += s.dynamics;
  if (witnesses > kMaxSwitchSites)
    Fail(equations, "[equations]: " + std::to_string(witnesses) +
                        " switch sites are reachable from the equations, more than the limit of " +
                        std::to_string(kMaxSwitchSites) + " (kMaxSwitchSites)");
  f.program = compiler.Finish();
}

// The states `s` reads, directly or through outputs.
void Loader::StatesOf(const Source& s, std::vector<bool>* states, std::vector<bool>* seen) const {
  for (const ExprNode& node : s.tree.nodes) {
    if (node.kind != ExprKind::kSymbol) continue;
    const std::string_view name = ExprName(node, s.text);
    for (std::size_t i = 0; i < file_->states.size(); ++i)
      if (file_->states[i].name == name) (*states)[i] = true;
    const int j = OutputIndex(name);
    if (j < 0 || (*seen)[static_cast<std::size_t>(j)]) continue;
    (*seen)[static_cast<std::size_t>(j)] = true;
    StatesOf(outputs_[static_cast<std::size_t>(j)], states, seen);
  }
}

void Loader::ReadSliding(const toml::table& t) {
  AllowOnly(t, {"surface", "project"}, "[sliding]");
  const toml::node* node = t.get("surface");
  if (node == nullptr) Fail(t, "[sliding]: missing key 'surface'");
  ModelFileSliding sl;
  sl.surface = String(*node, "[sliding]: 'surface'");
  const ModelFile& f = *file_;
  std::vector<bool> states(f.states.size(), false), seen(f.outputs.size(), false);
  for (std::size_t i = 0; i < f.states.size(); ++i)
    if (f.states[i].name == sl.surface) sl.surface_slot = f.states[i].slot, states[i] = true;
  for (std::size_t j = 0; j < f.outputs.size(); ++j)
    if (f.outputs[j].name == sl.surface)
      sl.surface_slot = f.outputs[j].slot, StatesOf(outputs_[j], &states, &seen);
  if (sl.surface_slot < 0)
    Fail(*node, "[sliding]: surface '" + Echo(sl.surface) + "' is not an output or a state");
  const std::span<const SwitchSite> sites = f.program.sites();
  for (std::size_t i = 0; i < sites.size(); ++i)
    if (sites[i].kind == SwitchKind::kSign && sites[i].dynamics &&
        sites[i].witness_slot == sl.surface_slot)
      sl.sites.push_back(static_cast<std::int32_t>(i));
  if (sl.sites.empty())
    Fail(*node, "sliding surface " + sl.surface + ": no sign(" + sl.surface + ") in the equations");
  if (const toml::node* project = t.get("project")) {
    const std::string name = String(*project, "[sliding]: 'project'");
    for (std::size_t i = 0; i < f.states.size(); ++i)
      if (f.states[i].name == name) sl.project_state = static_cast<int>(i);
    if (sl.project_state < 0)
      Fail(*project, "[sliding]: project '" + Echo(name) + "' is not a state");
    if (!states[static_cast<std::size_t>(sl.project_state)])
      Fail(*project, "[sliding]: surface " + sl.surface + " does not depend on the state " + name);
  } else {
    for (std::size_t i = 0; i < states.size(); ++i)
      if (states[i]) sl.project_state = static_cast<int>(i);
    if (sl.project_state < 0) Fail(*node, "sliding surface " + sl.surface + " depends on no state");
  }
  file_->sliding = std::move(sl);
}

std::shared_ptr<ModelFile> Loader::Load(const toml::table& root) {
  for (const auto& [key, value] : InFileOrder(root)) {
    const toml::key& k = *key;
    static constexpr std::string_view kTables[] = {"model",   "parameters", "states", "equations",
                                                   "outputs", "metrics",    "sliding"};
    if (std::find(std::begin(kTables), std::end(kTables), k.str()) != std::end(kTables)) continue;
    Fail(static_cast<long>(k.source().begin.line),
         "unknown table '" + Echo(k.str()) +
             "' (allowed: model, parameters, states, equations, outputs, metrics, sliding)");
  }
  ReadModel(*Table(root, "model", true));
  if (const toml::table* t = Table(root, "parameters", false)) ReadParameters(*t);
  ReadStates(*Table(root, "states", true));
  if (const toml::table* t = Table(root, "outputs", false)) ReadOutputs(*t);
  const toml::table& equations = *Table(root, "equations", true);
  ReadEquations(equations);
  ReadMetrics(*Table(root, "metrics", true));
  Compile(equations);
  if (const toml::table* t = Table(root, "sliding", false)) ReadSliding(*t);
  return file_;
}

std::shared_ptr<ModelFile> Parse(std::string_view text, const std::string& source,
                                 std::string* error) {
  constexpr std::size_t kAll = std::string::npos;
  if (text.size() > kMaxModelFileBytes) {
    *error = Echo(source + ": the file is larger than the limit of " +
                      std::to_string(kMaxModelFileBytes) + " bytes (kMaxModelFileBytes)",
                  kAll);
    return nullptr;
  }
  long line = 0;
  std::string why;
  if (!CheckTomlText(text, &line, &why)) {
    *error = Echo(source + ":" + std::to_string(line) + ": " + why, kAll);
    return nullptr;
  }
  try {
    const toml::table root = toml::parse(text, source);
    std::shared_ptr<ModelFile> file = Loader(source).Load(root);
    file->path = source;
    return file;
  } catch (const toml::parse_error& e) {
    std::string what(e.description());
    for (char& c : what)
      if (c == '\n') c = ' ';
    *error = Echo(source + ":" + std::to_string(e.source().begin.line) + ": " + what, kAll);
  } catch (const LoadError& e) {
    *error = Echo(e.what(), kAll);
  }
  return nullptr;
}

}  // namespace

std::shared_ptr<const ModelFile> ParseModelFile(std::string_view text,
                                                const std::string& source_name,
                                                std::string* error) {
  return Parse(text, source_name, error);
}

std::shared_ptr<const ModelFile> LoadModelFile(const std::string& path, std::string* error) {
  std::string text;
  try {
    text = ReadInputFile(path, kMaxModelFileBytes);
  } catch (const InputFileError& e) {
    std::string what = e.what();
    if (what.find("the limit of") != std::string::npos) what += " (kMaxModelFileBytes)";
    *error = Echo(what, std::string::npos);
    return nullptr;
  }
  std::shared_ptr<ModelFile> file = Parse(text, path, error);
  if (file == nullptr) return nullptr;
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  if (!ec) file->path = canonical.string();
  return file;
}

}  // namespace obsverify
