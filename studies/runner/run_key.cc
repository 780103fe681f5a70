#include "studies/runner/run_key.h"

#include "studies/byte_codec.h"
#include "studies/member_batches.h"

namespace obsverify {

// A field added to any of these must be added to the key, or two different runs could share
// one result.
static_assert(AggregateFieldCount<LoopConfig>() == 15, "update RunKey()");
static_assert(AggregateFieldCount<TimedKick>() == 5, "update RunKey()");
static_assert(AggregateFieldCount<PlantParams>() == 6, "update RunKey()");
static_assert(AggregateFieldCount<ControlGains>() == 2, "update RunKey()");

std::string RunKey(const LoopConfig& c, const SimulationOptions& o) {
  ByteWriter w;
  w.Enum(c.scheme);
  for (double v : {c.plant.J, c.plant.th1, c.plant.th2, c.plant.mlg, c.plant.vt, c.plant.u_max})
    w.F64(v);
  w.Enum(c.reference);
  w.F64(c.gains.kp);
  w.F64(c.gains.kv);
  w.F64(c.L);
  w.F64(c.nu);
  w.F64(c.layer_h);
  w.Bool(c.prior.has_value());
  if (c.prior) {
    w.F64((*c.prior)[0]);
    w.F64((*c.prior)[1]);
  }
  w.F64(c.xh2_0);
  w.F64(c.eo_0);
  for (double v : c.thh_0) w.F64(v);
  w.F64(c.k1);
  for (double v : c.gamma) w.F64(v);
  for (double v : c.x0) w.F64(v);
  for (double v : {c.kick.t, c.kick.size, c.kick.sign, c.kick.scale}) w.F64(v);
  w.I64(c.kick.state);
  return w.Take() + OptionsBytes(o);
}

}  // namespace obsverify
