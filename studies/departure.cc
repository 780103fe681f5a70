#include "studies/departure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include "solvers/metric_names.h"
#include "solvers/realisations/departure_runs.h"
#include "studies/parallel_for.h"

namespace obsverify {

bool StartsOnInvariant(const LoopConfig& c) {
  const std::array<double, 2> prior = c.EffectivePrior();
  return IsSta(c.scheme) && c.eo_0 == 0 && c.xh2_0 == c.x0[1] && prior[0] == c.plant.th1 &&
         prior[1] == c.plant.th2 && !c.kick.active();
}

namespace {

constexpr const char* kStateNames[] = {"x1", "x2", "eo", "xh2"};

}  // namespace

std::optional<int> ParseKickState(std::string_view name) {
  if (name == "xh1") return 2;
  for (int i = 0; i < 4; ++i)
    if (name == kStateNames[i]) return i;
  return std::nullopt;
}

std::string_view KickStateName(int state) {
  return state >= 0 && state < 4 ? kStateNames[state] : "state";
}

TimedKick KickShape::At(double t) const { return KickAt(t, state, size, sign); }

std::string KickShape::Label() const {
  const char s = sign < 0 ? '-' : '+';
  if (size == 0) return fmt::format("{}{}1ulp", KickStateName(state), s);
  return fmt::format("{}{}{:g}", KickStateName(state), s, size);
}

std::vector<KickShape> KickShapes::All() const {
  std::vector<KickShape> out;
  for (int st : states)
    for (double sz : sizes)
      for (double sg : signs) out.push_back({st, sz, sg});
  return out;
}

bool KickShapes::IsValid(std::string* error) const {
  const auto fail = [error](std::string e) {
    if (error) *error = std::move(e);
    return false;
  };
  if (states.empty() || sizes.empty() || signs.empty())
    return fail("kick shapes: states, sizes and signs must not be empty");
  for (int s : states)
    if (s < 0 || s > 3) return fail(fmt::format("kick shapes: state {} is not 0..3", s));
  for (double s : sizes)
    if (!(std::isfinite(s) && s >= 0 && s <= 1e-3))
      return fail(fmt::format("kick shapes: size {} is not in [0, 1e-3]", s));
  for (double s : signs)
    if (s != 1 && s != -1) return fail(fmt::format("kick shapes: sign {} is not +1 or -1", s));
  return true;
}

std::vector<double> UniformTimes(double t0, double t1, int n) {
  std::vector<double> t;
  for (int j = 0; j < n; ++j) t.push_back(t0 + (t1 - t0) * j / n);
  return t;
}

std::vector<DepartureSweepResult> DepartureSweep(const LoopConfig& base,
                                                 const SimulationOptions& options,
                                                 const std::vector<KickShape>& shapes,
                                                 const std::vector<double>& times, int threads) {
  const DepartureRunner runner(base, options);
  std::vector<DepartureSweepResult> out(shapes.size());
  ParallelFor(static_cast<long>(shapes.size()), threads, [&](long s) {
    std::vector<TimedKick> kicks;
    for (double t : times) kicks.push_back(shapes[s].At(t));
    out[s].shape = shapes[s];
    for (double t : times)
      out[s].t.push_back(static_cast<double>(KickStep(t, options.dt)) * options.dt);
    out[s].runs = runner.Run(kicks);
  });
  return out;
}

// Least squares of ISC = a - p t over the points at or after `from` that completed.
ChatteringFit FitChattering(const DepartureSweepResult& sweep, double from) {
  ChatteringFit f;
  double st = 0, sy = 0, stt = 0, sty = 0;
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = 0; i < sweep.t.size(); ++i) {
    if (sweep.t[i] < from || !sweep.runs[i].ok()) continue;
    pts.emplace_back(sweep.t[i], sweep.runs[i].metrics.isc);
  }
  f.points = static_cast<int>(pts.size());
  if (f.points < 3) return f;
  const double n = f.points;
  for (const auto& [t, y] : pts) {
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
  }
  const double den = n * stt - st * st;
  if (!(den > 0)) return f;
  const double slope = (n * sty - st * sy) / den;
  f.intercept = (sy - slope * st) / n;
  f.power = -slope;
  double ss = 0;
  for (const auto& [t, y] : pts) ss += std::pow(y - (f.intercept + slope * t), 2);
  f.residual = std::sqrt(ss / n) / std::abs(sy / n);
  return f;
}

bool ExplainOptions::IsValid(std::string* error) const {
  const auto fail = [error](std::string e) {
    if (error) *error = std::move(e);
    return false;
  };
  if (!shapes.IsValid(error)) return false;
  if (!(std::isfinite(coarse_step) && coarse_step > 0))
    return fail(fmt::format("ExplainOptions::coarse_step = {}: must be > 0", coarse_step));
  if (!(std::isfinite(t_begin) && t_begin >= 0))
    return fail(fmt::format("ExplainOptions::t_begin = {}: must be >= 0", t_begin));
  if (!std::isnan(t_end) && !(std::isfinite(t_end) && t_end > t_begin))
    return fail(fmt::format("ExplainOptions::t_end = {}: must be > t_begin", t_end));
  if (max_members < 1)
    return fail(fmt::format("ExplainOptions::max_members = {}: must be >= 1", max_members));
  return true;
}

std::vector<FigureMatch> MatchFigures(const std::vector<ExplainRun>& runs,
                                      const std::vector<SimulationResult>& results) {
  std::vector<FigureMatch> out;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    for (const ExplainFigure& f : runs[r].figures) {
      FigureMatch m;
      m.id = f.id;
      m.published = f.printed;
      if (results[r].ok()) {
        const int i = *MetricIndex(f.metric);
        m.value = MetricValue(results[r].metrics, i);
      }
      const std::optional<DigitAgreement> d = AgreeingDigits(f.printed, f.unit, m.value);
      m.printed = d ? d->printed : 0;
      m.agreeing = d ? d->agreeing : 0;
      m.miss = std::isfinite(m.value) ? std::abs(m.value - f.printed) / f.unit
                                      : std::numeric_limits<double>::infinity();
      out.push_back(std::move(m));
    }
  }
  return out;
}

namespace {

double WorstMiss(const std::vector<FigureMatch>& m) {
  double w = 0;
  for (const FigureMatch& f : m) w = std::max(w, f.miss);
  return w;
}

// Cells a candidate is split into at each level of the refinement: the lane width of the
// departure runner, so that one level's new steps of one run fill its lanes.
constexpr long kSplit = 8;

// A figure at a member: whether it agrees to every printed digit, and its signed deviation in
// units of the last printed digit (NaN for a run that did not complete).
struct Point {
  bool match = false;
  double d = std::numeric_limits<double>::quiet_NaN();
};

// The search of one kick shape: values are computed lazily per (run, grid step) and kept.
class ShapeSearch {
 public:
  ShapeSearch(const std::vector<ExplainRun>& runs,
              const std::vector<std::unique_ptr<DepartureRunner>>& runners, KickShape shape,
              double h, long max_members)
      : runs_(runs),
        runners_(runners),
        shape_(shape),
        h_(h),
        max_members_(max_members),
        memo_(runs.size()) {}

  // Computes run r at every step in ks not computed yet.
  void Evaluate(std::size_t r, const std::vector<long>& ks) {
    std::vector<TimedKick> kicks;
    std::vector<long> todo;
    for (long k : ks)
      if (!memo_[r].contains(k) && std::find(todo.begin(), todo.end(), k) == todo.end()) {
        todo.push_back(k);
        kicks.push_back(shape_.At(static_cast<double>(k) * h_));
      }
    if (kicks.empty()) return;
    std::vector<SimulationResult> res = runners_[r]->Run(kicks);
    for (std::size_t i = 0; i < todo.size(); ++i) memo_[r][todo[i]] = std::move(res[i]);
    members_ += static_cast<long>(todo.size());
  }

  // Figure agreement of run r at step k (computed).
  std::vector<Point> Points(std::size_t r, long k) const {
    std::vector<Point> out;
    const SimulationResult& res = memo_[r].at(k);
    for (const ExplainFigure& f : runs_[r].figures) {
      Point p;
      if (res.ok()) {
        const double v = MetricValue(res.metrics, *MetricIndex(f.metric));
        const std::optional<DigitAgreement> a = AgreeingDigits(f.printed, f.unit, v);
        p.match = a && a->all();
        p.d = (v - f.printed) / f.unit;
      }
      out.push_back(p);
    }
    return out;
  }

  // Whether run r's figures may all agree somewhere in [a, b]: each agrees at an end, comes
  // within kCandidateMargin units of its last printed digit at an end (the figures are
  // piecewise constant in t_d and need not be monotone between two steps), or its deviation
  // changes sign between the ends.
  bool Candidate(std::size_t r, long a, long b) const {
    const std::vector<Point> pa = Points(r, a), pb = Points(r, b);
    for (std::size_t i = 0; i < pa.size(); ++i) {
      if (pa[i].match || pb[i].match) continue;
      if (std::abs(pa[i].d) <= kCandidateMargin || std::abs(pb[i].d) <= kCandidateMargin) continue;
      if (!(pa[i].d * pb[i].d < 0)) return false;
    }
    return true;
  }

  // The worst |deviation| over every figure of the runs computed at step k, in units of the
  // last printed digit (infinite where a run did not complete).
  double JointMiss(long k) const {
    double w = 0;
    for (std::size_t r = 0; r < runs_.size(); ++r) {
      if (!memo_[r].contains(k)) continue;
      for (const Point& p : Points(r, k))
        w = std::max(w, std::isnan(p.d) ? INFINITY : std::abs(p.d));
    }
    return w;
  }

  bool JointMatch(long k) const {
    for (std::size_t r = 0; r < runs_.size(); ++r) {
      if (!memo_[r].contains(k)) return false;
      for (const Point& p : Points(r, k))
        if (!p.match) return false;
    }
    return true;
  }

  // Keeps the cells that are candidates for every run, evaluating run by run only the ends of
  // the cells still standing (the first run prunes most of them).
  std::vector<std::pair<long, long>> Filter(std::vector<std::pair<long, long>> cells) {
    for (std::size_t r = 0; r < runs_.size() && !cells.empty(); ++r) {
      std::vector<long> ends;
      for (const auto& [a, b] : cells) {
        ends.push_back(a);
        ends.push_back(b);
      }
      Evaluate(r, ends);
      std::vector<std::pair<long, long>> kept;
      for (const auto& c : cells)
        if (Candidate(r, c.first, c.second)) kept.push_back(c);
      cells = std::move(kept);
    }
    return cells;
  }

  ShapeExplanation Run(const std::vector<long>& coarse) {
    std::vector<std::pair<long, long>> cells;
    for (std::size_t j = 0; j + 1 < coarse.size(); ++j)
      cells.emplace_back(coarse[j], coarse[j + 1]);
    Evaluate(0, coarse);  // the whole coarse grid of the first run, for the best miss too
    cells = Filter(std::move(cells));
    const long coarse_members = members_;  // the budget counts the refinement only
    // Refinement, level by level: every candidate cell wider than one grid step is split into
    // up to kSplit cells of equal width (so that each level's new steps fill the lanes), until
    // none is wider than a step or the next level would pass max_members; the cells left wider
    // than a step bound the windows' resolution.
    for (;;) {
      // The cells to split this level, closest to a joint agreement first, as many as the
      // member budget allows; the others stay as they are.
      std::vector<std::size_t> order;
      for (std::size_t c = 0; c < cells.size(); ++c)
        if (cells[c].second - cells[c].first > 1) order.push_back(c);
      std::vector<double> score(cells.size(), 0);
      for (std::size_t c : order)
        score[c] = std::min(JointMiss(cells[c].first), JointMiss(cells[c].second));
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t x, std::size_t y) { return score[x] < score[y]; });
      std::vector<char> split(cells.size(), 0);
      long added = 0;
      for (std::size_t c : order) {
        const long parts = std::min<long>(kSplit, cells[c].second - cells[c].first);
        const long cost = (parts - 1) * static_cast<long>(runs_.size());
        if (members_ - coarse_members + added + cost > max_members_) break;
        split[c] = 1;
        added += cost;
      }
      if (added == 0) break;
      std::vector<std::pair<long, long>> next;
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const auto [a, b] = cells[c];
        if (!split[c]) {
          next.emplace_back(a, b);
          continue;
        }
        const long parts = std::min<long>(kSplit, b - a);
        long prev = a;
        for (long j = 1; j <= parts; ++j) {
          const long k = j == parts ? b : a + (b - a) * j / parts;
          next.emplace_back(prev, k);
          prev = k;
        }
      }
      cells = Filter(std::move(next));
    }
    return Collect(cells);
  }

 private:
  ShapeExplanation Collect(const std::vector<std::pair<long, long>>& cells) {
    ShapeExplanation e;
    e.shape = shape_;
    e.resolution = h_;
    // Windows: consecutive joint matches among the points computed for every run, joined where
    // a kept cell spans them (a cell one step wide: adjacent steps; a wider one, left by the
    // member budget, with both ends agreeing: its width is the window's resolution).
    std::vector<long> matched;
    for (const auto& [k, res] : memo_[0])
      if (JointMatch(k)) matched.push_back(k);
    for (long k : matched) {
      const double t = static_cast<double>(k) * h_;
      const bool joins =
          !e.windows.empty() &&
          std::any_of(cells.begin(), cells.end(), [&](const std::pair<long, long>& c) {
            return c.second == k && std::llround(e.windows.back().hi / h_) == c.first;
          });
      if (joins) {
        const long width = k - std::llround(e.windows.back().hi / h_);
        e.resolution = std::max(e.resolution, static_cast<double>(width) * h_);
        e.windows.back().hi = t;
      } else {
        e.windows.push_back({t, t});
      }
    }
    BestMiss(&e);
    return e;
  }

  // The member with the smallest worst miss over every figure; the first run's best coarse
  // points are completed for the other runs when none was.
  void BestMiss(ShapeExplanation* e) {
    long best_k = -1;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [k, res] : memo_[0]) {
      double w = 0;
      for (const Point& p : Points(0, k))
        w = std::max(w, std::isnan(p.d) ? INFINITY : std::abs(p.d));
      if (w < best) {
        best = w;
        best_k = k;
      }
    }
    if (best_k < 0) return;
    std::vector<long> complete;
    for (const auto& [k, res] : memo_[0]) {
      bool all = true;
      for (std::size_t r = 1; r < runs_.size(); ++r) all = all && memo_[r].contains(k);
      if (all) complete.push_back(k);
    }
    if (complete.empty()) {
      for (std::size_t r = 1; r < runs_.size(); ++r) Evaluate(r, {best_k});
      complete.push_back(best_k);
    }
    for (long k : complete) {
      std::vector<SimulationResult> at;
      for (std::size_t r = 0; r < runs_.size(); ++r) at.push_back(memo_[r].at(k));
      std::vector<FigureMatch> m = MatchFigures(runs_, at);
      const double w = WorstMiss(m);
      if (w < e->best_miss) {
        e->best_miss = w;
        e->best_t = static_cast<double>(k) * h_;
        e->best = std::move(m);
      }
    }
  }

 public:
  long members() const { return members_; }

 private:
  const std::vector<ExplainRun>& runs_;
  const std::vector<std::unique_ptr<DepartureRunner>>& runners_;
  KickShape shape_;
  double h_;
  long max_members_;
  std::vector<std::map<long, SimulationResult>> memo_;
  long members_ = 0;
};

void CheckRuns(const std::vector<ExplainRun>& runs) {
  if (runs.empty()) throw std::invalid_argument("departure explanation: no runs");
  const SimulationOptions& o = runs.front().options;
  for (const ExplainRun& r : runs) {
    if (!StartsOnInvariant(r.config))
      throw std::invalid_argument("departure explanation: run '" + r.id +
                                  "' does not start on the invariant (an STA run with "
                                  "xh(0) = x(0) and no kick)");
    if (r.options.dt != o.dt || r.options.T != o.T)
      throw std::invalid_argument("departure explanation: run '" + r.id +
                                  "' has another step or horizon than '" + runs.front().id + "'");
    if (r.figures.empty())
      throw std::invalid_argument("departure explanation: run '" + r.id + "' has no figure");
    for (const ExplainFigure& f : r.figures)
      if (!MetricIndex(f.metric) || !AgreeingDigits(f.printed, f.unit, f.printed))
        throw std::invalid_argument("departure explanation: figure '" + f.id +
                                    "' is not a printed ise, itae or isc value");
  }
}

}  // namespace

Explanation ExplainByDeparture(const std::vector<ExplainRun>& runs, const ExplainOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  CheckRuns(runs);
  const double h = runs.front().options.dt;
  const double T = runs.front().options.T;
  const double t_end = std::isnan(options.t_end) ? T : std::min(options.t_end, T);
  std::vector<long> coarse;
  for (long j = 0;; ++j) {
    const double t = options.t_begin + static_cast<double>(j) * options.coarse_step;
    if (!(t < t_end)) break;
    const long k = KickStep(t, h);
    if (static_cast<double>(k) * h < T && (coarse.empty() || k > coarse.back()))
      coarse.push_back(k);
  }
  std::vector<std::unique_ptr<DepartureRunner>> runners(runs.size());
  ParallelFor(static_cast<long>(runs.size()), options.threads, [&](long r) {
    runners[r] = std::make_unique<DepartureRunner>(runs[r].config, runs[r].options);
  });
  const std::vector<KickShape> shapes = options.shapes.All();
  Explanation ex;
  ex.shapes.resize(shapes.size());
  std::vector<long> members(shapes.size());
  ParallelFor(static_cast<long>(shapes.size()), options.threads, [&](long s) {
    ShapeSearch search(runs, runners, shapes[s], h, options.max_members);
    ex.shapes[s] = search.Run(coarse);
    members[s] = search.members();
  });
  for (const ExplainRun& r : runs) ex.run_ids.push_back(r.id);
  for (long m : members) ex.members += m;
  ex.resolution = h;
  for (const ShapeExplanation& e : ex.shapes) ex.resolution = std::max(ex.resolution, e.resolution);
  return ex;
}

bool Explanation::Explained() const {
  return std::any_of(shapes.begin(), shapes.end(),
                     [](const ShapeExplanation& s) { return !s.windows.empty(); });
}

const ShapeExplanation* Explanation::Best() const {
  const ShapeExplanation* best = nullptr;
  for (const ShapeExplanation& s : shapes)
    if (best == nullptr || s.best_miss < best->best_miss) best = &s;
  return best;
}

namespace {

std::string Windows(const std::vector<Window>& w) {
  std::string s;
  for (const Window& x : w) {
    if (!s.empty()) s += " U ";
    s += x.lo == x.hi ? fmt::format("{{{:.4g}}}", x.lo)
                      : fmt::format("[{:.4g}, {:.4g}]", x.lo, x.hi);
  }
  return s;
}

}  // namespace

std::string Explanation::Describe() const {
  if (Explained()) {
    std::string s = "explained by one departure at t_d in ";
    bool first = true;
    for (const ShapeExplanation& e : shapes) {
      if (e.windows.empty()) continue;
      s += fmt::format("{}{} s ({})", first ? "" : "; ", Windows(e.windows), e.shape.Label());
      first = false;
    }
    return s;
  }
  const ShapeExplanation* b = Best();
  if (b == nullptr || b->best.empty()) return "no single departure explains them";
  std::string s =
      fmt::format("no single departure explains them; closest t_d = {:.4g} s ({}):", b->best_t,
                  b->shape.Label());
  for (const FigureMatch& f : b->best)
    s += fmt::format(" {} {:.6g} ({} of {} digits)", f.id, f.value, f.agreeing, f.printed);
  return s;
}

}  // namespace obsverify
