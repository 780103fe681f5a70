// The byte codecs (studies/byte_codec.h) of the solvers' result types, for the jobs of a
// distributed run (studies/distributed_for.h). Every field is written; a decoded result equals
// the computed one bit for bit, so what rank 0 writes does not depend on which rank ran a job.
#pragma once

#include "solvers/simulation_result.h"
#include "studies/byte_codec.h"

namespace obsverify {

void Encode(ByteWriter& w, const Metrics& m);
void Decode(ByteReader& r, Metrics* m);
void Encode(ByteWriter& w, const PathMetrics& p);
void Decode(ByteReader& r, PathMetrics* p);
void Encode(ByteWriter& w, const SolverStatistics& s);
void Decode(ByteReader& r, SolverStatistics* s);
// A status, refusing bytes that name none (ByteCodecError).
SimulationStatus DecodeStatus(ByteReader& r);
void Encode(ByteWriter& w, const SimulationResult& s);
void Decode(ByteReader& r, SimulationResult* s);

}  // namespace obsverify
