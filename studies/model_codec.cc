#include "studies/model_codec.h"

#include "studies/result_codec.h"

namespace obsverify {

void Encode(ByteWriter& w, const ModelRunResult& r) {
  w.Enum(r.status);
  w.Str(r.message);
  w.Str(r.note);
  w.F64(r.t_end);
  w.F64(r.diverged_at);
  Encode(w, r.metrics);
  Encode(w, r.stats);
  w.Bool(r.on_invariant);
  w.F64(r.departed_at);
}

void Decode(ByteReader& r, ModelRunResult* out) {
  out->status = DecodeStatus(r);
  out->message = r.Str();
  out->note = r.Str();
  out->t_end = r.F64();
  out->diverged_at = r.F64();
  Decode(r, &out->metrics);
  Decode(r, &out->stats);
  out->on_invariant = r.Bool();
  out->departed_at = r.F64();
}
static_assert(AggregateFieldCount<ModelRunResult>() == 9, "update Encode/Decode(ModelRunResult)");

}  // namespace obsverify
