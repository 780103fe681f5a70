#include "verify/verifier.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "solvers/metric_names.h"
#include "studies/spec/measure.h"
#include "studies/spec/study_file.h"
#include "studies/spec/toml_reader.h"
#include "verify/claims_file.h"

namespace obsverify {
namespace {

// A mode's share of the ensemble as a count: a percentage of a mode that holds a single member
// would dress one run up as a statistic.
std::string Share(int count, int of, bool named = true) {
  const char* of_what = named ? " of the round-off ensemble" : "";
  if (count == 1) return fmt::format("one member{}", of_what);
  return fmt::format("{} of {} members{}", count, of, of_what);
}

// The ensemble and its modes, each mode's size as a count ("9530..9542 (63 of 64 members)").
std::string EnsembleNote(const FigureAnalysis& a) {
  std::string s =
      fmt::format("round-off ensemble: {} ({} members", RoundoffClassName(a.cls), a.members);
  if (a.failed > 0) s += fmt::format(", {} failed", a.failed);
  if (a.on_invariant > 0) s += fmt::format(", {} on the invariant", a.on_invariant);
  s += "): ";
  const int generic = a.members - a.failed - a.on_invariant;
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    const Mode& m = a.modes[i];
    if (i > 0) s += "; ";
    s += m.lo == m.hi ? fmt::format("{:.5g}", m.lo) : fmt::format("{:.5g}..{:.5g}", m.lo, m.hi);
    s += " (" + Share(m.count, generic, false) + ")";
  }
  s += fmt::format("; exact {:.5g}", a.exact);
  s += a.exact_mode >= 0 ? " inside" : " outside every mode";
  return s;
}

}  // namespace

std::vector<std::string> RoundoffNotes(const Judgement& j, const PublishedValue& published) {
  std::vector<std::string> notes;
  if (j.roundoff && !j.roundoff->modes.empty()) {
    const FigureAnalysis& a = *j.roundoff;
    notes.push_back(EnsembleNote(a));
    if (j.verdict == Verdict::kReproducedGeneric)
      notes.push_back(fmt::format(
          "the exact run ({:.5g}) sits on a non-generic invariant; the generic value {:.5g} "
          "({}) matches",
          *j.exact, *j.measured, Share(j.mode_members, j.generic_members)));
    if (j.verdict == Verdict::kRealisation)
      notes.push_back(fmt::format(
          "the published value is one realisation: it lies in a mode of {} ({}), not at the "
          "exact run's {:.5g}",
          Share(j.mode_members, j.generic_members), RoundoffClassName(a.cls), *j.exact));
  }
  if (j.digits && published.kind == PublishedValue::Kind::kValue && j.measured) {
    const DigitAgreement& d = *j.digits;
    if (d.all()) {
      notes.push_back(fmt::format("printed digits agree ({} of {})", d.agreeing, d.printed));
    } else if (d.agreeing == d.printed - 1) {
      notes.push_back(
          fmt::format("last printed digit off: paper {}, ours {:.{}g} ({} of {} "
                      "significant digits agree)",
                      published.text, *j.measured, d.printed + 1, d.agreeing, d.printed));
    } else {
      notes.push_back(
          fmt::format("{} of {} printed significant digits agree", d.agreeing, d.printed));
    }
  }
  return notes;
}

namespace {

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
    } else if (const ModelRunSpec* m = s->FindModelRun(parts->run)) {
      const auto it = m->published.find(std::string(parts->metric));
      if (it != m->published.end()) pub = &it->second;
    } else if (s->FindModelLadder(parts->run) != nullptr || s->FindModelMap(parts->run)) {
      // A ladder or a map publishes nothing of its own.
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

// The member count of the ensemble mode that holds the judged value (0 if none).
int JudgedModeCount(const Judgement& j) {
  if (!j.roundoff || !j.measured) return 0;
  for (const Mode& m : j.roundoff->modes)
    if (m.lo <= *j.measured && *j.measured <= m.hi) return m.count;
  return 0;
}

// The verdict becomes `realisation` of a departure at `t`, with value v.
void RealiseByDeparture(const Claim& claim, double v, const std::string& how, ClaimResult* r,
                        std::vector<std::string>* notes) {
  Judgement j = Judge(claim.published, claim.tolerance, v);
  if (j.verdict != Verdict::kReproduced) return;
  j.exact = r->judgement.exact;
  j.roundoff = r->judgement.roundoff;
  j.verdict = Verdict::kRealisation;
  r->judgement = j;
  notes->push_back(fmt::format("realised by {}: {:.6g}", how, v));
}

void DesignNote(const ClaimResult& r, std::vector<std::string>* notes) {
  if (r.departure_members == 0) {
    if (r.judgement.roundoff && !r.judgement.roundoff->modes.empty())
      notes->push_back(
          "no member of its ensemble is kicked during the run (its run does not start on the "
          "invariant, or the figure is formed from other rows): its modes come from the t = 0 "
          "kicks and the arithmetic realisations");
    return;
  }
  std::string times;
  for (double t : r.departure_hits) times += (times.empty() ? "" : ", ") + fmt::format("{:g}", t);
  notes->push_back(
      r.departure_hits.empty()
          ? fmt::format("no member of the departure design ({} members) reproduces every "
                        "printed digit",
                        r.departure_members)
          : fmt::format("the departure design reproduces every printed digit at t_d = {} s "
                        "({} of {} members)",
                        times, r.departure_hits.size(), r.departure_members));
}

// The departure notes, and the verdict where only a departure reproduces the printed digits:
// a claim that differs is a realisation of a departure that reproduces it (a member of the
// departure design, or its group's best member); a realisation that rests on one member alone
// and that no departure reproduces differs.
void ApplyDeparture(const Claim& claim, const ExplainGroup* group, ClaimResult* r,
                    std::vector<std::string>* notes) {
  DesignNote(*r, notes);
  const FigureMatch* grouped = nullptr;
  const ShapeExplanation* best = nullptr;
  if (group != nullptr) {
    notes->push_back(GroupNote(*group));
    best = group->explanation.Best();
    // The group's best member reproduces this figure (whether or not it reproduces the others:
    // the group's note says which).
    if (group->error.empty() && best != nullptr)
      for (const FigureMatch& f : best->best)
        if (f.id == claim.id && f.printed > 0 && f.agreeing == f.printed) grouped = &f;
  }
  if (r->judgement.verdict == Verdict::kDiffers) {
    if (!r->departure_hits.empty())
      RealiseByDeparture(
          claim, r->departure_values.front(),
          fmt::format("the departure design's member at t_d = {:g} s", r->departure_hits.front()),
          r, notes);
    else if (grouped != nullptr)
      RealiseByDeparture(claim, grouped->value,
                         fmt::format("one departure at t_d = {:.4g} s ({}), the group's "
                                     "closest joint member",
                                     best->best_t, best->shape.Label()),
                         r, notes);
    return;
  }
  if (r->judgement.verdict == Verdict::kRealisation && JudgedModeCount(r->judgement) == 1 &&
      r->departure_hits.empty() && grouped == nullptr) {
    r->judgement.verdict = Verdict::kDiffers;
    notes->push_back(
        "differs: only one member of the ensemble lands on the printed value, and no departure "
        "reproduces it");
  }
}

}  // namespace

bool ClaimResult::unexpected() const {
  switch (claim->expect) {
    case Expectation::kReproduce:
      return judgement.verdict != Verdict::kReproduced;
    case Expectation::kReproduceGeneric:
      return judgement.verdict != Verdict::kReproducedGeneric;
    case Expectation::kRealisation:
      return judgement.verdict != Verdict::kRealisation;
    case Expectation::kDiffer:
    case Expectation::kNotCheckable:
      break;
  }
  return false;
}

ClaimResult JudgeClaim(const Claim& claim, const StudySet& set, const std::vector<Claim>& all,
                       const ExplainGroup* group) {
  ClaimResult r;
  r.claim = &claim;
  r.group = group;
  std::vector<std::string> notes;
  if (!claim.reason.empty()) notes.push_back(claim.reason);
  std::optional<double> measured;
  std::optional<FigureAnalysis> analysis;
  if (claim.expect != Expectation::kNotCheckable) {
    // The claim's value in the exact runs (member -1) or in round-off member i of every run it
    // refers to, so that ratios and differences are formed member by member.
    const auto evaluate = [&](int member, StudySet::MemberInfo* info, std::string* why) {
      const ReferenceResolver studies = set.Resolver(member, info);
      const ReferenceResolver resolve = [&](const ExpressionReference& ref,
                                            std::string* w) -> std::optional<double> {
        if (ref.kind == ExpressionReference::Kind::kPublished &&
            ref.name.find('/') == std::string::npos) {
          for (const Claim& c : all)
            if (c.id == ref.name) {
              if (c.published.kind == PublishedValue::Kind::kValue) return c.published.value;
              if (w) *w = "claim '" + ref.name + "' publishes a bound, not a value";
              return std::nullopt;
            }
          if (w) *w = "no claim '" + ref.name + "'";
          return std::nullopt;
        }
        return studies(ref, w);
      };
      return EvaluateMeasure(claim.measure, resolve, why);
    };
    std::string why;
    StudySet::MemberInfo exact_info;
    measured = evaluate(-1, &exact_info, &why);
    if (!measured) notes.push_back("not measured: " + why);
    if (exact_info.ensemble && measured) {
      const int n = set.MaxMembers();
      std::vector<double> values(n);
      std::vector<char> on_invariant(n);
      for (int i = 0; i < n; ++i) {
        StudySet::MemberInfo info;
        values[i] = evaluate(i, &info, nullptr).value_or(std::numeric_limits<double>::quiet_NaN());
        on_invariant[i] = info.on_invariant;
        if (std::isnan(info.kick_t)) continue;
        ++r.departure_members;
        const std::optional<DigitAgreement> d = AgreeingDigits(claim.published, values[i]);
        if (d && d->all()) {
          r.departure_hits.push_back(info.kick_t);
          r.departure_values.push_back(values[i]);
        }
      }
      analysis = AnalyseFigure(*measured, values, on_invariant);
    }
  }
  r.judgement = analysis ? JudgeWithEnsemble(claim.published, claim.tolerance, measured, *analysis)
                         : Judge(claim.published, claim.tolerance, measured);
  for (std::string& n : RoundoffNotes(r.judgement, claim.published)) notes.push_back(std::move(n));
  ApplyDeparture(claim, group, &r, &notes);
  if (!claim.note.empty()) notes.push_back(claim.note);
  for (const std::string& n : notes) r.note += (r.note.empty() ? "" : " | ") + n;
  return r;
}

std::unique_ptr<Verification> Verification::Run(const std::string& data_dir,
                                                const RunnerOptions& options,
                                                const std::string& claims_file) {
  std::unique_ptr<Verification> v(new Verification);
  const std::string claims = claims_file.empty() ? data_dir + "/claims.toml" : claims_file;
  const std::vector<std::string> files =
      claims_file.empty() ? std::vector<std::string>{} : ClaimStudyFiles(claims);
  if (files.empty()) {
    v->studies_ = LoadStudies(data_dir + "/studies");
  } else {
    std::set<std::string> ids;
    for (const std::string& f : files) {
      v->studies_.push_back(LoadStudy(f));
      if (!ids.insert(v->studies_.back().id).second)
        throw DataFileError(f + ": study id '" + v->studies_.back().id +
                            "' is used by another file");
    }
  }
  v->claims_ = LoadClaims(claims);
  v->claims_path_ = claims;
  v->header_ = LoadClaimsHeader(claims);
  CheckPublishedAgree(v->claims_, v->studies_, claims);
  v->set_ = StudySet::Run(v->studies_, options);
  v->groups_ = ExplainGroups(v->claims_, v->studies_, VerifyExplainOptions(options.threads));
  for (const Claim& c : v->claims_)
    v->results_.push_back(JudgeClaim(c, v->set_, v->claims_, FindGroup(v->groups_, c.id)));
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
      case Verdict::kReproducedGeneric:
        ++s.reproduced_generic;
        break;
      case Verdict::kRealisation:
        ++s.realisation;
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
