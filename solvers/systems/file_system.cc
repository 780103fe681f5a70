#include "solvers/systems/file_system.h"

#include <algorithm>
#include <cmath>

namespace obsverify {
namespace {

std::int8_t SignOf(double v) { return static_cast<std::int8_t>((v > 0) - (v < 0)); }

}  // namespace

const SwitchSite* FirstJumpSite(const ModelFile& file) {
  for (const SwitchSite& s : file.program.sites()) {
    if (!s.dynamics) continue;
    if (s.kind == SwitchKind::kSign || s.kind == SwitchKind::kCompare ||
        s.kind == SwitchKind::kCondition)
      return &s;
  }
  return nullptr;
}

FileSystemCore::FileSystemCore(const ModelFile* file, std::span<const double> parameters,
                               ExpressionRealisation realisation, int n)
    : file_(file), realisation_(realisation), n_(n), width_(n + 1) {
  const ExpressionProgram& p = file_->program;
  slots_.assign(static_cast<std::size_t>(p.slot_count()), 0.0);
  for (std::size_t i = 0; i < file_->parameters.size() && i < parameters.size(); ++i)
    slots_[file_->parameters[i].slot] = parameters[i];
  // The input rows of the forward mode: e_j for state j, e_n for t, 0 for the parameters. The
  // program writes every other row, so they are seeded once.
  grads_.assign(slots_.size() * width_, 0.0);
  for (int j = 0; j < n_; ++j) grads_[file_->states[j].slot * width_ + j] = 1.0;
  grads_[file_->t_slot * width_ + n_] = 1.0;

  const std::span<const SwitchSite> sites = p.sites();
  side_.assign(sites.size(), 0);
  surface_site_.assign(sites.size(), 0);
  free_site_.assign(sites.size(), 0);
  if (file_->sliding)
    for (std::int32_t i : file_->sliding->sites) surface_site_[i] = 1;
  witness_owner_.assign(kNumWitnesses, -1);
  int next = 4;
  for (std::size_t i = 0; i < sites.size(); ++i) {
    if (!sites[i].dynamics) {
      // A held side of 0 leaves a site free (models/expression_program.h), except sat, whose
      // region 0 is its linear piece: only those need settling.
      free_site_[i] = sites[i].kind == SwitchKind::kSat;
      has_free_sites_ |= free_site_[i] != 0;
      continue;
    }
    if (static_cast<int>(dynamics_.size()) == kMaxSwitchSites) break;  // the loader's limit
    const int k = static_cast<int>(dynamics_.size());
    dynamics_.push_back(static_cast<int>(i));
    if (surface_site_[i]) {
      witness_.push_back(-1);
      continue;
    }
    witness_.push_back(next);
    for (int w = 0; w < sites[i].witness_count(); ++w) witness_owner_[next++] = k;
  }
}

void FileSystemCore::Load(double t, const double* x) const {
  slots_[file_->t_slot] = t;
  for (int j = 0; j < n_; ++j) slots_[file_->states[j].slot] = x[j];
  last_t_ = t;
}

SwitchHold FileSystemCore::HoldOf(const FileMode& mode, double override_value) const {
  for (std::size_t k = 0; k < dynamics_.size(); ++k) {
    const int i = dynamics_[k];
    side_[i] = surface_site_[i] ? static_cast<std::int8_t>(mode.branch) : mode.side[k];
  }
  SwitchHold hold;
  hold.side = side_;
  if (mode.sliding) {
    hold.override_sites = file_->sliding->sites;
    hold.override_value = override_value;
  }
  return hold;
}

void FileSystemCore::SettleFreeSites(const SwitchHold& hold) const {
  const ExpressionProgram& p = file_->program;
  // A site's witness is computed before the site, so each pass fixes at least the first wrong
  // site in program order: at most one pass per site.
  for (std::size_t pass = 0; pass <= side_.size(); ++pass) {
    bool changed = false;
    for (std::size_t i = 0; i < side_.size(); ++i) {
      if (!free_site_[i]) continue;
      const std::int8_t s = p.FreeSide(static_cast<int>(i), slots_.data());
      if (s != 0 && s != side_[i]) {
        side_[i] = s;
        changed = true;
      }
    }
    if (!changed) return;
    p.Evaluate(realisation_, &hold, slots_.data());
  }
}

void FileSystemCore::Run(const FileMode* mode, double t, const double* x, double override_value,
                         bool settle) const {
  Load(t, x);
  if (mode == nullptr) {
    file_->program.Evaluate(realisation_, nullptr, slots_.data());
    return;
  }
  const SwitchHold hold = HoldOf(*mode, override_value);
  file_->program.Evaluate(realisation_, &hold, slots_.data());
  if (settle && has_free_sites_) SettleFreeSites(hold);
}

void FileSystemCore::RunDual(const SwitchHold* hold, double t, const double* x) const {
  Load(t, x);
  file_->program.EvaluateDual(realisation_, hold, slots_.data(), grads_.data(), width_);
}

// d/dt of a slot along the field of the last RunDual: grad_x(slot) . f + d(slot)/dt.
double FileSystemCore::Rate(int slot) const {
  const double* g = &grads_[static_cast<std::size_t>(slot) * width_];
  double rate = g[n_];
  for (int j = 0; j < n_; ++j) rate += g[j] * slots_[file_->states[j].derivative_slot];
  return rate;
}

// sdot+ and sdot- of docs/model_files.md, "Filippov sliding": the rate of s along the field
// with the surface's sign sites held at +1 and at -1, the other sites as `mode` holds them.
FileSystemCore::Slopes FileSystemCore::SurfaceSlopes(const FileMode& mode, double t,
                                                     const double* x) const {
  const int s = file_->sliding->surface_slot;
  FileMode m = mode;
  m.sliding = false;
  Slopes out;
  m.branch = 1;
  SwitchHold hold = HoldOf(m, 0);
  RunDual(&hold, t, x);
  out.plus = Rate(s);
  m.branch = -1;
  hold = HoldOf(m, 0);
  RunDual(&hold, t, x);
  out.minus = Rate(s);
  return out;
}

// Filippov's equivalent value: the sigma in [-1, 1] for which the convex combination
// (1 + sigma)/2 f+ + (1 - sigma)/2 f- is tangent to s = 0 (docs/model_files.md, "Filippov
// sliding"; the relay's and the STA's in docs/model.md).
double FileSystemCore::SigmaOf(const FileMode& mode, double t, const double* x) const {
  const Slopes sl = SurfaceSlopes(mode, t, x);
  return (sl.plus + sl.minus) / (sl.minus - sl.plus);
}

void FileSystemCore::RunSettled(const FileMode* mode, double t, const double* x) const {
  const double sigma = mode != nullptr && mode->sliding ? SigmaOf(*mode, t, x) : 0.0;
  Run(mode, t, x, sigma, true);
}

FileOutputs FileSystemCore::Eval(const FileMode* mode, double t, const double* x,
                                 double* dxdt) const {
  RunSettled(mode, t, x);
  FileOutputs out;
  if (mode != nullptr) {
    out.held = true;
    out.mode = *mode;
  }
  if (dxdt != nullptr)
    for (int j = 0; j < n_; ++j) dxdt[j] = slots_[file_->states[j].derivative_slot];
  const std::size_t metrics = std::min<std::size_t>(file_->metrics.size(), kMaxModelMetrics);
  for (std::size_t k = 0; k < metrics; ++k)
    out.metric[k] = slots_[file_->metrics[k].integrand_slot];
  if (file_->invariant)
    out.on_invariant = slots_[file_->invariant->lhs_slot] == slots_[file_->invariant->rhs_slot];
  return out;
}

void FileSystemCore::OutputsAt(const FileOutputs& y, double t, const double* x,
                               double* outputs) const {
  RunSettled(y.held ? &y.mode : nullptr, t, x);
  for (std::size_t i = 0; i < file_->outputs.size(); ++i)
    outputs[i] = slots_[file_->outputs[i].slot];
}

void FileSystemCore::Witnesses(const FileMode& mode, double t, const double* x, double* g) const {
  std::fill(g, g + kNumWitnesses, 1.0);
  double sigma = 0;
  if (mode.sliding) {
    sigma = SigmaOf(mode, t, x);
    g[kWitnessSurface] = 1.0 - sigma;
    g[kWitnessSlidingLow] = 1.0 + sigma;
  }
  Run(&mode, t, x, sigma, false);
  if (has_surface() && !mode.sliding) g[kWitnessSurface] = slots_[file_->sliding->surface_slot];
  const std::span<const SwitchSite> sites = file_->program.sites();
  for (std::size_t k = 0; k < dynamics_.size(); ++k) {
    const int w = witness_[k];
    if (w < 0) continue;
    const SwitchSite& site = sites[dynamics_[k]];
    const double v = slots_[site.witness_slot];
    if (site.kind == SwitchKind::kSat) {
      g[w] = v - 1.0;
      g[w + 1] = v + 1.0;
    } else {
      g[w] = v;
    }
  }
}

// The side of every dynamics site off the surface in the free field at (t, x); on a site's
// switching itself the side the motion goes to: the sign of its witness's rate along the free
// field (as own_model::CartLoop::ModeAt does for the Coulomb friction).
FileMode FileSystemCore::FreeSides(double t, const double* x) const {
  Run(nullptr, t, x, 0, false);
  bool dual = false;
  const std::span<const SwitchSite> sites = file_->program.sites();
  FileMode m;
  for (std::size_t k = 0; k < dynamics_.size(); ++k) {
    if (witness_[k] < 0) continue;
    const SwitchSite& site = sites[dynamics_[k]];
    const double v = slots_[site.witness_slot];
    const bool sat = site.kind == SwitchKind::kSat;
    const bool on_switch = sat ? std::abs(v) == 1.0 : v == 0.0;
    if (!on_switch) {
      m.side[k] = sat ? static_cast<std::int8_t>(v > 1.0 ? 1 : v < -1.0 ? -1 : 0) : SignOf(v);
      continue;
    }
    if (!dual) {
      RunDual(nullptr, t, x);  // the same values, bit for bit, and their gradients
      dual = true;
    }
    const double rate = Rate(site.witness_slot);
    if (sat) {
      m.side[k] = v > 0 ? static_cast<std::int8_t>(rate > 0 ? 1 : 0)
                        : static_cast<std::int8_t>(rate < 0 ? -1 : 0);
    } else {
      m.side[k] = SignOf(rate);
    }
  }
  return m;
}

// Off the surface the branch is sign(s); on it the side both fields push to, or 0 where they
// push onto it from both sides (the solver then asks SlidingAdmissible). Never `sliding`.
FileMode FileSystemCore::ModeAt(double t, const double* x) const {
  FileMode m = FreeSides(t, x);
  if (!has_surface()) return m;
  const double s = slots_[file_->sliding->surface_slot];
  if (s != 0.0) {
    m.branch = SignOf(s);
    return m;
  }
  const Slopes sl = SurfaceSlopes(m, t, x);
  m.branch = sl.plus > 0 ? 1 : sl.minus < 0 ? -1 : 0;
  return m;
}

FileMode FileSystemCore::AfterWitness(FileMode m, int slot, int direction) const {
  if (slot == kWitnessSurface && has_surface()) {
    if (m.sliding) {
      m.sliding = false;  // sigma_eq reached +1
      m.branch = 1;
    } else {
      m.branch = direction > 0 ? 1 : -1;
    }
  } else if (slot == kWitnessSlidingLow && m.sliding) {
    m.sliding = false;  // sigma_eq reached -1
    m.branch = -1;
  } else if (slot >= 4 && slot < kNumWitnesses && witness_owner_[slot] >= 0) {
    const int k = witness_owner_[slot];
    if (file_->program.sites()[dynamics_[k]].kind == SwitchKind::kSat) {
      // a - 1 up: into +1; down: back to 0. a + 1 down: into -1; up: back to 0.
      const bool upper = slot == witness_[k];
      m.side[k] =
          static_cast<std::int8_t>(upper ? (direction > 0 ? 1 : 0) : (direction < 0 ? -1 : 0));
    } else {
      m.side[k] = static_cast<std::int8_t>(direction > 0 ? 1 : -1);
    }
  }
  return m;
}

bool FileSystemCore::Holds(const FileMode& m, double t, const double* x) const {
  const FileMode free = ModeAt(t, x);
  const std::span<const SwitchSite> sites = file_->program.sites();
  for (std::size_t k = 0; k < dynamics_.size(); ++k) {
    if (witness_[k] < 0) continue;
    const SwitchKind kind = sites[dynamics_[k]].kind;
    if (kind == SwitchKind::kCondition) continue;  // not held: nothing to keep
    if (kind == SwitchKind::kSat) {
      if (free.side[k] != m.side[k]) return false;
    } else if (free.side[k] != 0 && free.side[k] != m.side[k]) {
      return false;
    }
  }
  if (!has_surface()) return true;
  return m.sliding || free.branch == 0 || free.branch == m.branch;
}

double FileSystemCore::Residual(const double* x) const {
  if (!has_surface()) return 0.0;
  Run(nullptr, last_t_, x, 0, false);
  return slots_[file_->sliding->surface_slot];
}

bool FileSystemCore::Admissible(double t, const double* x) const {
  if (!has_surface()) return false;
  const Slopes sl = SurfaceSlopes(FreeSides(t, x), t, x);
  return sl.plus < 0 && 0 < sl.minus;
}

double FileSystemCore::Sigma(double t, const double* x) const {
  if (!has_surface()) return 0.0;
  return SigmaOf(FreeSides(t, x), t, x);
}

// The scale of s's resolution: max |x_j| over the states s depends on (nonzero gradient).
double FileSystemCore::Scale(const double* x) const {
  if (!has_surface()) return 0.0;
  RunDual(nullptr, last_t_, x);
  const double* g = &grads_[static_cast<std::size_t>(file_->sliding->surface_slot) * width_];
  double scale = 0;
  for (int j = 0; j < n_; ++j)
    if (g[j] != 0.0) scale = std::max(scale, std::abs(x[j]));
  return scale;
}

// One Newton step on s in the project state: exact for an s linear in it, as the surfaces of a
// first-order sliding mode usually are (eo = xh1 - x1).
void FileSystemCore::Project(double* x) const {
  if (!has_surface()) return;
  RunDual(nullptr, last_t_, x);
  const int s = file_->sliding->surface_slot;
  const int p = file_->sliding->project_state;
  const double d = grads_[static_cast<std::size_t>(s) * width_ + p];
  if (d != 0.0 && std::isfinite(d)) x[p] -= slots_[s] / d;
}

void FileSystemCore::Jacobian(const FileMode* mode, double t, const double* x, double* dfdx,
                              double* dfdt) const {
  if (mode == nullptr) {
    RunDual(nullptr, t, x);
  } else {
    // While sliding, sigma_eq is held at its value at (t, x): the Jacobian of the held piece
    // leaves out d sigma_eq / dx (a Newton matrix, not the exact Jacobian of the Filippov field).
    const double sigma = mode->sliding ? SigmaOf(*mode, t, x) : 0.0;
    const SwitchHold hold = HoldOf(*mode, sigma);
    RunDual(&hold, t, x);
  }
  for (int i = 0; i < n_; ++i) {
    const double* g = &grads_[static_cast<std::size_t>(file_->states[i].derivative_slot) * width_];
    for (int j = 0; j < n_; ++j) dfdx[i * n_ + j] = g[j];
    dfdt[i] = g[n_];
  }
}

void FileSystemCore::MetricJacobian(const FileOutputs& y, double t, const double* x, double* dgdx,
                                    double* dgdt) const {
  if (!y.held) {
    RunDual(nullptr, t, x);
  } else {
    const double sigma = y.mode.sliding ? SigmaOf(y.mode, t, x) : 0.0;
    Run(&y.mode, t, x, sigma, true);  // the free sites' sides, then their gradients
    const SwitchHold hold = HoldOf(y.mode, sigma);
    RunDual(&hold, t, x);
  }
  for (int k = 0; k < kMaxModelMetrics; ++k) {
    const bool used = k < static_cast<int>(file_->metrics.size());
    const double* g =
        used ? &grads_[static_cast<std::size_t>(file_->metrics[k].integrand_slot) * width_]
             : nullptr;
    for (int j = 0; j < n_; ++j) dgdx[k * n_ + j] = used ? g[j] : 0.0;
    dgdt[k] = used ? g[n_] : 0.0;
  }
}

}  // namespace obsverify
