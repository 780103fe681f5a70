#include "verify/departure_groups.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "solvers/loop/simulate.h"
#include "solvers/metric_names.h"
#include "studies/spec/measure.h"

namespace obsverify {

ExplainOptions VerifyExplainOptions(int threads) {
  ExplainOptions o;
  // xh2 kicked by +-1e-15 (the one-ulp shapes are left to `roundoff --explain`), and a bisection
  // budget that keeps `reproduce` to seconds: windows wider than it reports at its resolution.
  o.shapes.sizes = {1e-15};
  o.max_members = 400;
  o.threads = threads;
  return o;
}

namespace {

// The run a claim refers to and its figure; throws std::invalid_argument with the reason.
std::pair<const StudyRun*, ExplainFigure> ClaimFigure(const Claim& c,
                                                      const std::vector<Study>& studies,
                                                      std::string* run_id) {
  const auto ref = c.measure.kind == Measure::Kind::kReference ? ParseStudyReference(c.measure.text)
                                                               : std::nullopt;
  if (!ref || ref->run.empty() || !MetricIndex(ref->metric))
    throw std::invalid_argument("claim '" + c.id +
                                "': an explained claim must be a reference study/run.ise, "
                                ".itae or .isc");
  for (const Study& s : studies) {
    if (s.id != ref->study) continue;
    const StudyRun* run = s.FindRun(ref->run);
    if (run == nullptr) break;
    *run_id = std::string(ref->study) + "/" + std::string(ref->run);
    if (c.published.kind != PublishedValue::Kind::kValue)
      throw std::invalid_argument("claim '" + c.id + "': an explained claim prints a value");
    return {run, ExplainFigure{c.id, std::string(ref->metric), c.published.value,
                               c.published.last_digit_unit}};
  }
  throw std::invalid_argument("claim '" + c.id + "': no run '" + c.measure.text + "'");
}

ExplainGroup Search(const std::string& id, const std::vector<const Claim*>& members,
                    const std::vector<Study>& studies, const ExplainOptions& options) {
  ExplainGroup g;
  g.id = id;
  std::vector<ExplainRun> runs;
  try {
    for (const Claim* c : members) {
      g.claims.push_back(c->id);
      std::string run_id;
      auto [run, figure] = ClaimFigure(*c, studies, &run_id);
      auto it = std::find_if(runs.begin(), runs.end(),
                             [&](const ExplainRun& r) { return r.id == run_id; });
      if (it == runs.end()) {
        runs.push_back({run_id, ResolveConfig(run->config, run->options), run->options, {}});
        it = runs.end() - 1;
      }
      it->figures.push_back(std::move(figure));
    }
    // The run with the most figures first: it prunes the coarse grid for the others.
    std::stable_sort(runs.begin(), runs.end(), [](const ExplainRun& a, const ExplainRun& b) {
      return a.figures.size() > b.figures.size();
    });
    g.explanation = ExplainByDeparture(runs, options);
  } catch (const std::invalid_argument& e) {
    g.error = e.what();
  }
  return g;
}

}  // namespace

std::vector<ExplainGroup> ExplainGroups(const std::vector<Claim>& claims,
                                        const std::vector<Study>& studies,
                                        const ExplainOptions& options) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Claim*>> members;
  for (const Claim& c : claims) {
    if (c.explain_group.empty()) continue;
    if (!members.contains(c.explain_group)) order.push_back(c.explain_group);
    members[c.explain_group].push_back(&c);
  }
  std::vector<ExplainGroup> out;
  for (const std::string& id : order) out.push_back(Search(id, members[id], studies, options));
  return out;
}

const ExplainGroup* FindGroup(const std::vector<ExplainGroup>& groups, const std::string& claim) {
  for (const ExplainGroup& g : groups)
    if (std::find(g.claims.begin(), g.claims.end(), claim) != g.claims.end()) return &g;
  return nullptr;
}

std::string GroupNote(const ExplainGroup& g) {
  if (!g.error.empty()) return fmt::format("departure (group {}): not searched: {}", g.id, g.error);
  return fmt::format("departure (group {}, {} figures of {} runs): {}", g.id, g.claims.size(),
                     g.explanation.run_ids.size(), g.explanation.Describe());
}

}  // namespace obsverify
