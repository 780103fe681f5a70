#include "verify/claims_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

#include "studies/spec/study_file.h"
#include "studies/spec/toml_reader.h"
#include "studies/spec/user_text.h"

namespace obsverify {

std::string_view ExpectationName(Expectation e) { return NameOf(kExpectationNames, e); }

namespace {

bool ValidGroupId(const std::string& id) {
  return !id.empty() && std::all_of(id.begin(), id.end(), [](unsigned char ch) {
    return std::isalnum(ch) || ch == '_' || ch == '-';
  });
}

// A tolerance other than the default is only for a number less precise than its printed digits:
// it must say which kind of number it is (tolerance_kind) and why (tolerance_reason).
Tolerance ReadTolerance(const TomlReader& r, const toml::table& t, const std::string& ctx) {
  const toml::node* tol = t.get("tolerance");
  if (tol == nullptr) {
    for (const char* key : {"tolerance_kind", "tolerance_reason"})
      if (t.get(key) != nullptr) r.Fail(t.get(key), ctx + ": '" + key + "' without a 'tolerance'");
    return {};
  }
  std::string error;
  std::optional<Tolerance> parsed;
  if (tol->is_string()) {
    parsed = ParseTolerance(*tol->value<std::string_view>(), &error);
  } else if (tol->is_number()) {
    parsed = ParseTolerance(std::to_string(*tol->value<double>()), &error);
  } else {
    error = "tolerance must be \"<p>%\" or a number";
  }
  if (!parsed) r.Fail(tol, ctx + ": " + error);
  Tolerance out = *parsed;
  const std::optional<std::string> kind = r.String(t, "tolerance_kind", ctx);
  if (!kind)
    r.Fail(tol, ctx + ": a tolerance other than the default needs a 'tolerance_kind' (" +
                    AlternativesText(kToleranceCategoryNames) + ")");
  const std::optional<Tolerance::Category> category = ParseToleranceCategory(*kind);
  if (!category)
    r.Fail(t.get("tolerance_kind"), ctx + ": tolerance_kind must be " +
                                        AlternativesText(kToleranceCategoryNames) + ", not '" +
                                        EchoText(*kind) + "'");
  out.category = *category;
  out.reason = r.String(t, "tolerance_reason", ctx).value_or("");
  if (out.reason.empty())
    r.Fail(tol, ctx + ": a tolerance other than the default needs a 'tolerance_reason'");
  return out;
}

}  // namespace

std::vector<Claim> LoadClaims(const std::string& path) {
  const TomlReader r(path);
  r.AllowOnly(r.root(), {"claim", "studies", "title", "description"}, "top level");
  std::vector<Claim> claims;
  std::set<std::string> ids;
  for (const toml::table* t : r.Tables(r.root(), "claim")) {
    Claim c;
    c.id = *r.String(*t, "id", "[[claim]]", true);
    const std::string ctx = "claim '" + EchoText(c.id) + "'";
    if (!ids.insert(c.id).second) r.Fail(t->get("id"), ctx + ": duplicate id");
    if (c.id.find('/') != std::string::npos || c.id.find('{') != std::string::npos)
      r.Fail(t->get("id"), ctx + ": an id may not contain '/' or braces");
    r.AllowOnly(
        *t,
        {"id", "where", "quantity", "published", "tolerance", "tolerance_kind", "tolerance_reason",
         "ref", "formula", "args", "expr", "expect", "reason", "note", "explain_group"},
        ctx);
    c.where = *r.String(*t, "where", ctx, true);
    c.quantity = *r.String(*t, "quantity", ctx, true);
    const toml::node* pub = t->get("published");
    if (pub == nullptr) r.Fail(t, ctx + ": missing key 'published'");
    c.published = ReadPublishedFromToml(r, *pub, ctx);
    c.tolerance = ReadTolerance(r, *t, ctx);
    c.measure = ReadMeasureFromToml(r, *t, ctx, false);
    const std::string expect = r.String(*t, "expect", ctx).value_or("reproduce");
    if (const std::optional<Expectation> e = FromName(kExpectationNames, expect)) {
      c.expect = *e;
    } else {
      r.Fail(t->get("expect"), ctx + ": expect must be " + AlternativesText(kExpectationNames) +
                                   ", not '" + EchoText(expect) + "'");
    }
    c.reason = r.String(*t, "reason", ctx).value_or("");
    c.note = r.String(*t, "note", ctx).value_or("");
    c.explain_group = r.String(*t, "explain_group", ctx).value_or("");
    if (t->get("explain_group") != nullptr && !ValidGroupId(c.explain_group))
      r.Fail(t->get("explain_group"), ctx + ": explain_group must be letters, digits, '_' or '-'");
    if (c.expect != Expectation::kReproduce && c.reason.empty())
      r.Fail(t, ctx + ": expect = '" + EchoText(expect) + "' needs a 'reason'");
    if (c.expect == Expectation::kNotCheckable && !c.measure.empty())
      r.Fail(t, ctx + ": a not-checkable claim has no measure (ref, formula or expr)");
    if (c.expect != Expectation::kNotCheckable && c.measure.empty())
      r.Fail(t, ctx + ": needs a measure (ref, formula or expr) or expect = 'not-checkable'");
    if (c.measure.kind == Measure::Kind::kExpression) {
      std::vector<ExpressionReference> refs;
      CheckExpression(c.measure.text, &refs, nullptr);
      c.internal = !refs.empty();
      for (const ExpressionReference& e : refs)
        c.internal &= e.kind == ExpressionReference::Kind::kPublished;
    }
    claims.push_back(std::move(c));
  }
  if (claims.empty()) r.Fail(&r.root(), "no [[claim]] entries");
  return claims;
}

ClaimsHeader LoadClaimsHeader(const std::string& path) {
  const TomlReader r(path);
  ClaimsHeader h;
  const std::optional<std::string> title = r.String(r.root(), "title", "top level");
  const std::optional<std::string> description = r.String(r.root(), "description", "top level");
  if (title && title->empty()) r.Fail(r.root().get("title"), "top level: 'title' is empty");
  // A description alone would be silently left out of the report.
  if (description && !title)
    r.Fail(r.root().get("description"), "top level: 'description' without a 'title'");
  h.title = title.value_or("");
  h.description = description.value_or("");
  return h;
}

std::vector<std::string> ClaimStudyFiles(const std::string& path) {
  const TomlReader r(path);
  std::vector<std::string> files;
  const toml::node* n = r.root().get("studies");
  if (n == nullptr) return files;
  const toml::array* a = n->as_array();
  if (a == nullptr || a->empty())
    r.Fail(n, "top level: 'studies' must be a non-empty array of study files");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (const toml::node& e : *a) {
    if (!e.is_string()) r.Fail(&e, "top level: 'studies' must hold file names only");
    r.CheckText(e, *e.value<std::string_view>(), "studies", "top level");
    files.push_back((folder / std::string(*e.value<std::string_view>())).string());
  }
  return files;
}

}  // namespace obsverify
