// The byte codec (studies/byte_codec.h) of a model run's result, for the jobs of a distributed
// run (studies/distributed_for.h): every field is written, so a decoded result equals the
// computed one bit for bit.
#pragma once

#include "solvers/systems/model_registry.h"
#include "studies/byte_codec.h"

namespace obsverify {

void Encode(ByteWriter& w, const ModelRunResult& r);
void Decode(ByteReader& r, ModelRunResult* out);

}  // namespace obsverify
