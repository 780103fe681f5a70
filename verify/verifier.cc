#include "verify/verifier.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "solvers/metric_names.h"
#include "studies/spec/measure.h"
#include "studies/spec/study_file.h"
#include "studies/spec/toml_reader.h"
#include "verify/claims_file.h"

namespace obsverify {
namespace {

// The run a plain reference points at ("study/run.metric"), to report its ensemble.
const RunOutcome* ReferencedRun(const Measure& m, const StudySet& set, std::string* metric) {
  if (m.kind != Measure::Kind::kReference) return nullptr;
  const std::optional<StudyReference> parts = ParseStudyReference(m.text);
  if (!parts || parts->metric.empty()) return nullptr;
  const StudyResults* s = set.Find(parts->study);
  if (s == nullptr) return nullptr;
  *metric = std::string(parts->metric);
  for (std::size_t i = 0; i < s->study->runs.size(); ++i)
    if (s->study->runs[i].id == parts->run) return &s->runs[i];
  return nullptr;
}

std::string EnsembleNote(const RunOutcome& run, const std::string& metric,
                         const PublishedValue& published) {
  if (!run.ensemble) return "";
  const EnsembleSummary& e = *run.ensemble;
  const Spread* s = FindMetric(e, metric);
  if (s == nullptr) return "";
  std::string note = fmt::format(
      "round-off ensemble ({} members, xh2(0) moved by +-1..{} eps): median {:.5g}, range "
      "[{:.5g}, {:.5g}]; unperturbed {:.5g} {}",
      e.members, e.members / 2, s->median, s->min, s->max, s->base,
      s->base_inside ? "inside the range" : "outside the range (round-off sensitive)");
  if (published.kind == PublishedValue::Kind::kValue) {
    const double tol = std::max(0.01 * std::abs(published.value), published.last_digit_unit);
    const bool inside = published.value >= s->min - tol && published.value <= s->max + tol;
    note += inside ? "; the published value lies within the ensemble (to the tolerance)"
                   : "; the published value lies outside the ensemble";
  }
  return note;
}

// A claim that measures a study cell must quote the same published number as the study
// file: the paper's figures are typed twice (tables and claims), so they are checked against
// each other when loaded.
void CheckPublishedAgree(const std::vector<Claim>& claims, const std::vector<Study>& studies,
                         const std::string& path) {
  for (const Claim& c : claims) {
    if (c.measure.kind != Measure::Kind::kReference) continue;
    const std::optional<StudyReference> parts = ParseStudyReference(c.measure.text);
    if (!parts) continue;  // CheckMeasure refused it when the claims were read
    const std::string study(parts->study), rest(parts->row);
    const Study* s = nullptr;
    for (const Study& t : studies)
      if (t.id == study) s = &t;
    if (s == nullptr)
      throw DataFileError(path + ": claim '" + c.id + "': no study '" + study + "'");
    const PublishedValue* pub = nullptr;
    if (const DerivedRow* d = s->FindDerived(rest)) {
      if (d->published) pub = &*d->published;
    } else {
      const StudyRun* r = s->FindRun(parts->run);
      if (r == nullptr || parts->metric.empty())
        throw DataFileError(path + ": claim '" + c.id + "': study '" + study +
                            "' has no run or derived row '" + rest + "'");
      const auto it = r->published.find(std::string(parts->metric));
      if (it != r->published.end()) pub = &it->second;
    }
    // The same figure may be quoted to fewer digits elsewhere in the paper (0.0298 in the text
    // for Table 6's 0.02985): it must agree to within rounding of the coarser quote.
    const double half_unit =
        0.5 * std::max(pub ? pub->last_digit_unit : 0.0, c.published.last_digit_unit);
    if (pub != nullptr && (pub->kind != c.published.kind ||
                           std::abs(pub->value - c.published.value) > half_unit * (1 + 1e-9)))
      throw DataFileError(path + ": claim '" + c.id + "' quotes " + c.published.text + " but " +
                          s->path + " has " + pub->text + " for " + c.measure.text);
  }
}

}  // namespace

bool ClaimResult::unexpected() const {
  return claim->expect == Expectation::kReproduce && judgement.verdict != Verdict::kReproduced;
}

ClaimResult JudgeClaim(const Claim& claim, const StudySet& set, const std::vector<Claim>& all) {
  ClaimResult r;
  r.claim = &claim;
  std::vector<std::string> notes;
  if (!claim.reason.empty()) notes.push_back(claim.reason);
  std::optional<double> measured;
  if (claim.expect != Expectation::kNotCheckable) {
    const ReferenceResolver studies = set.Resolver();
    const ReferenceResolver resolve = [&](const ExpressionReference& ref,
                                          std::string* why) -> std::optional<double> {
      if (ref.kind == ExpressionReference::Kind::kPublished &&
          ref.name.find('/') == std::string::npos) {
        for (const Claim& c : all)
          if (c.id == ref.name) {
            if (c.published.kind == PublishedValue::Kind::kValue) return c.published.value;
            if (why) *why = "claim '" + ref.name + "' publishes a bound, not a value";
            return std::nullopt;
          }
        if (why) *why = "no claim '" + ref.name + "'";
        return std::nullopt;
      }
      return studies(ref, why);
    };
    std::string why;
    measured = EvaluateMeasure(claim.measure, resolve, &why);
    if (!measured) notes.push_back("not measured: " + why);
    std::string metric;
    if (const RunOutcome* run = ReferencedRun(claim.measure, set, &metric)) {
      const std::string e = EnsembleNote(*run, metric, claim.published);
      if (!e.empty()) notes.push_back(e);
    }
  }
  r.judgement = Judge(claim.published, claim.tolerance, measured);
  if (!claim.note.empty()) notes.push_back(claim.note);
  for (const std::string& n : notes) r.note += (r.note.empty() ? "" : " | ") + n;
  return r;
}

std::unique_ptr<Verification> Verification::Run(const std::string& data_dir,
                                                const RunnerOptions& options) {
  std::unique_ptr<Verification> v(new Verification);
  v->studies_ = LoadStudies(data_dir + "/studies");
  v->claims_ = LoadClaims(data_dir + "/claims.toml");
  CheckPublishedAgree(v->claims_, v->studies_, data_dir + "/claims.toml");
  v->set_ = StudySet::Run(v->studies_, options);
  for (const Claim& c : v->claims_) v->results_.push_back(JudgeClaim(c, v->set_, v->claims_));
  return v;
}

VerificationSummary Verification::Summary() const {
  VerificationSummary s;
  for (const ClaimResult& r : results_) {
    ++s.total;
    switch (r.judgement.verdict) {
      case Verdict::kReproduced:
        ++s.reproduced;
        break;
      case Verdict::kDiffers:
        ++s.differs;
        break;
      case Verdict::kNotCheckable:
        ++s.not_checkable;
        break;
    }
    s.unexpected += r.unexpected();
  }
  return s;
}

}  // namespace obsverify
