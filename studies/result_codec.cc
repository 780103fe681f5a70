#include "studies/result_codec.h"

namespace obsverify {

// A field added to one of these structs must be added to its codec below too: these counts
// stop the build until both are updated.
static_assert(AggregateFieldCount<Metrics>() == 3, "update Encode/Decode(Metrics)");
static_assert(AggregateFieldCount<PathMetrics>() == 8, "update Encode/Decode(PathMetrics)");
static_assert(AggregateFieldCount<SolverStatistics>() == 6,
              "update Encode/Decode(SolverStatistics)");
static_assert(AggregateFieldCount<SimulationResult>() == 8,
              "update Encode/Decode(SimulationResult)");

void Encode(ByteWriter& w, const Metrics& m) {
  w.F64(m.ise);
  w.F64(m.itae);
  w.F64(m.isc);
}

void Decode(ByteReader& r, Metrics* m) {
  m->ise = r.F64();
  m->itae = r.F64();
  m->isc = r.F64();
}

void Encode(ByteWriter& w, const PathMetrics& p) {
  w.F64(p.eo_sup);
  w.F64(p.e2_sup);
  w.F64(p.u_tv);
  w.Bool(p.on_invariant);
  w.Bool(p.started_on_invariant);
  w.F64(p.departed_at);
  w.F64(p.eo_departed_at);
  w.F64(p.time_off_invariant);
}

void Decode(ByteReader& r, PathMetrics* p) {
  p->eo_sup = r.F64();
  p->e2_sup = r.F64();
  p->u_tv = r.F64();
  p->on_invariant = r.Bool();
  p->started_on_invariant = r.Bool();
  p->departed_at = r.F64();
  p->eo_departed_at = r.F64();
  p->time_off_invariant = r.F64();
}

void Encode(ByteWriter& w, const SolverStatistics& s) {
  for (long v : {s.steps, s.rhs_evals, s.rejected_steps, s.roots, s.sliding_intervals, s.jac_evals})
    w.I64(v);
}

void Decode(ByteReader& r, SolverStatistics* s) {
  for (long* v : {&s->steps, &s->rhs_evals, &s->rejected_steps, &s->roots, &s->sliding_intervals,
                  &s->jac_evals})
    *v = static_cast<long>(r.I64());
}

SimulationStatus DecodeStatus(ByteReader& r) {
  const SimulationStatus status = r.Enum<SimulationStatus>();
  if (status != SimulationStatus::kNotRun && status != SimulationStatus::kOk &&
      status != SimulationStatus::kDiverged && status != SimulationStatus::kFailed)
    throw ByteCodecError("result bytes: unknown simulation status");
  return status;
}

void Encode(ByteWriter& w, const SimulationResult& s) {
  w.Enum(s.status);
  w.Str(s.message);
  w.Str(s.note);
  w.F64(s.t_end);
  w.F64(s.diverged_at);
  Encode(w, s.metrics);
  Encode(w, s.path);
  Encode(w, s.stats);
}

void Decode(ByteReader& r, SimulationResult* s) {
  s->status = DecodeStatus(r);
  s->message = r.Str();
  s->note = r.Str();
  s->t_end = r.F64();
  s->diverged_at = r.F64();
  Decode(r, &s->metrics);
  Decode(r, &s->path);
  Decode(r, &s->stats);
}

}  // namespace obsverify
