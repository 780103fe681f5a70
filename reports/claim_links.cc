#include "reports/claim_links.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <string_view>

namespace obsverify::reports {
namespace {

bool IsDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// `where` up to its first " (": "Cart, Table 1 (internal)" -> "Cart, Table 1".
std::string Prefix(const std::string& where) { return where.substr(0, where.find(" (")); }

// The integer part of the number at s[i] ("9" of "9.2"); *end is set past the whole number.
std::string IntegerAt(const std::string& s, std::size_t i, std::size_t* end) {
  std::size_t j = i;
  while (j < s.size() && IsDigit(s[j])) ++j;
  const std::string integer = s.substr(i, j - i);
  while (j + 1 < s.size() && s[j] == '.' && IsDigit(s[j + 1])) {
    ++j;
    while (j < s.size() && IsDigit(s[j])) ++j;
  }
  *end = j;
  return integer;
}

// The locations named at s[i]: "Table 6 Panel C" -> {"Table 6"}, "Tables 7 and 8" ->
// {"Table 7", "Table 8"}, "Conclusions" -> {"Conclusions"}; empty when none starts there.
std::vector<std::string> LocationsAt(const std::string& s, std::size_t i) {
  if (i > 0 && std::isalpha(static_cast<unsigned char>(s[i - 1]))) return {};
  if (s.compare(i, 11, "Conclusions") == 0) return {"Conclusions"};
  for (std::string_view kind : {"Table", "Section", "Figure"}) {
    if (s.compare(i, kind.size(), kind) != 0) continue;
    std::size_t j = i + kind.size();
    const bool plural = j < s.size() && s[j] == 's';
    if (plural) ++j;
    std::vector<std::string> out;
    while (j + 1 < s.size() && s[j] == ' ' && IsDigit(s[j + 1])) {
      out.push_back(std::string(kind) + " " + IntegerAt(s, j + 1, &j));
      if (!plural) break;
      if (s.compare(j, 1, ",") == 0)
        ++j;
      else if (s.compare(j, 4, " and") == 0)
        j += 4;
      else
        break;
    }
    return out;
  }
  return {};
}

// The study of a reference "study/..."; empty when `text` is none.
std::string StudyOfReference(std::string_view text) {
  const std::optional<StudyReference> r = ParseStudyReference(text);
  return r ? std::string(r->study) : "";
}

// The study of the first open...close bracketed reference to a study in `text`.
std::string FirstBracketedStudy(const std::string& text, char open, char close) {
  for (std::size_t i = text.find(open); i != std::string::npos; i = text.find(open, i + 1)) {
    const std::size_t j = text.find(close, i + 1);
    if (j == std::string::npos) break;
    const std::string study = StudyOfReference(std::string_view(text).substr(i + 1, j - i - 1));
    if (!study.empty()) return study;
  }
  return "";
}

}  // namespace

std::vector<std::string> WhereSections(const std::string& where, bool paper) {
  std::vector<std::string> out;
  for (std::size_t i = 0; paper && i < where.size(); ++i)
    for (std::string& l : LocationsAt(where, i))
      if (std::find(out.begin(), out.end(), l) == out.end()) out.push_back(std::move(l));
  if (out.empty()) out.push_back(Prefix(where));
  return out;
}

std::string ClaimSection(const std::string& where, bool paper) {
  return WhereSections(where, paper).front();
}

std::string FirstStudyOf(const Measure& m) {
  switch (m.kind) {
    case Measure::Kind::kReference:
      return StudyOfReference(m.text);
    case Measure::Kind::kExpression: {
      const std::string measured = FirstBracketedStudy(m.text, '[', ']');
      return measured.empty() ? FirstBracketedStudy(m.text, '{', '}') : measured;
    }
    case Measure::Kind::kFormula:
    case Measure::Kind::kNone:
      break;
  }
  return "";
}

std::string FirstClaimOf(const Measure& m) {
  if (m.kind != Measure::Kind::kExpression) return "";
  for (std::size_t i = m.text.find('{'); i != std::string::npos; i = m.text.find('{', i + 1)) {
    const std::size_t j = m.text.find('}', i + 1);
    if (j == std::string::npos) break;
    const std::string name = m.text.substr(i + 1, j - i - 1);
    if (!ParseStudyReference(name)) return name;
  }
  return "";
}

std::string ClaimBackLink(const Claim& claim, const std::vector<StudyAnchor>& sections,
                          bool paper) {
  const std::string study = FirstStudyOf(claim.measure);
  for (const StudyAnchor& s : sections)
    if (!study.empty() && s.study == study) return "#" + s.anchor;
  const std::string section = ClaimSection(claim.where, paper);
  for (const StudyAnchor& s : sections)
    if (WhereSections(s.where, paper).front() == section) return "#" + s.anchor;
  for (const StudyAnchor& s : sections) {
    const std::vector<std::string> named = WhereSections(s.where, paper);
    if (std::find(named.begin(), named.end(), section) != named.end()) return "#" + s.anchor;
  }
  return "";
}

ClaimsByReference IndexClaims(const std::vector<Claim>& claims) {
  ClaimsByReference index;
  for (const Claim& c : claims)
    if (c.measure.kind == Measure::Kind::kReference) index[c.measure.text].push_back(c.id);
  return index;
}

ClaimCell ClaimCellOf(const ClaimsByReference& index, const std::string& reference) {
  const auto it = index.find(reference);
  if (it == index.end()) return {};
  ClaimCell cell;
  for (const std::string& id : it->second) cell.text += (cell.text.empty() ? "" : ", ") + id;
  cell.href = "#claim-" + it->second.front();
  return cell;
}

}  // namespace obsverify::reports
