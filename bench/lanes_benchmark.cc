// Batched members against the scalar loop (solvers/loop/lane_euler_sta.h,
// studies/member_batches.h): the plain members of one default round-off ensemble, h = 1 ms, T = 60
// s, run one by one through Simulate() and in lanes of 8 and 16, all in one benchmark run,
// single-threaded, so items_per_second is runs per second per core and the ratios are taken within
// the run:
//
//   build/obsverify-bench --benchmark_filter='Members'
//
//   Members/<config>/scalar        the plain members, Simulate() one by one
//   Members/<config>/lanes:W       the same members, SimulateLanes<W> (bit-identical)
//   Members/<config>/vector:W      the same members in the vector realisation (libmvec)
//   Ensemble/<config>/scalar       the whole default ensemble (64 members), one by one
//   Ensemble/<config>/batched      the same through BatchMembers()/RunMemberBatch() (8 lanes)
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <string>
#include <vector>

#include "solvers/loop/lane_euler_sta.h"
#include "solvers/loop/simulate.h"
#include "solvers/realisations/vector_math.h"
#include "studies/member_batches.h"
#include "studies/roundoff.h"

namespace obsverify {
namespace {

struct EnsembleConfig {
  const char* name;
  LoopConfig config;
};

std::vector<EnsembleConfig> Configs() {
  LoopConfig bl_b;  // Panel B of the discretisation study, b.l. STA
  bl_b.scheme = Scheme::kStaBoundaryLayer;
  bl_b.gains = {6400, 160};
  bl_b.L = 40;
  bl_b.xh2_0 = 2;
  bl_b.prior = std::array<double, 2>{0.01, 0.01};
  LoopConfig sign_a;  // the (1600, 1100), L = 20, 1 ms sign ensemble of the paper's Table 3
  sign_a.scheme = Scheme::kStaSign;
  sign_a.gains = {1600, 1100};
  sign_a.L = 20;
  LoopConfig implicit_b = bl_b;
  implicit_b.scheme = Scheme::kStaImplicit;
  return {{"bl_B", bl_b}, {"sign_A_L20", sign_a}, {"implicit_B", implicit_b}};
}

SimulationOptions Options() {
  SimulationOptions o;
  o.solver = "euler";
  o.dt = 1e-3;
  o.T = 60;
  return o;
}

// The members of realisation a of the default ensemble, as configurations.
std::vector<LoopConfig> MemberConfigs(const LoopConfig& base, Arithmetic a) {
  std::vector<LoopConfig> out;
  for (const RoundoffMember& m : RoundoffMembers(base, Options(), RoundoffOptions{}))
    if (m.arithmetic == a) out.push_back(m.Apply(base));
  return out;
}

void BM_MembersScalar(benchmark::State& state, LoopConfig base) {
  const std::vector<LoopConfig> configs = MemberConfigs(base, Arithmetic::kPlain);
  const SimulationOptions o = Options();
  for (auto _ : state)
    for (const LoopConfig& c : configs) benchmark::DoNotOptimize(Simulate(c, o));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(configs.size()));
}

template <int W>
void BM_MembersLanes(benchmark::State& state, LoopConfig base, Arithmetic a) {
  const std::vector<LoopConfig> configs = MemberConfigs(base, Arithmetic::kPlain);
  SimulationOptions o = Options();
  o.arithmetic = a;
  for (auto _ : state)
    for (std::size_t i = 0; i < configs.size(); i += W) {
      const std::size_t n = std::min<std::size_t>(W, configs.size() - i);
      benchmark::DoNotOptimize(SimulateLanes<W>(std::span(configs).subspan(i, n), o));
    }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(configs.size()));
}

void BM_Ensemble(benchmark::State& state, LoopConfig base, bool batched) {
  const SimulationOptions o = Options();
  const std::vector<RoundoffMember> members = RoundoffMembers(base, o, RoundoffOptions{});
  const std::vector<MemberBatch> batches = BatchMembers(base, o, members);
  std::vector<SimulationResult> r(members.size());
  for (auto _ : state) {
    if (batched) {
      for (const MemberBatch& b : batches) {
        std::vector<SimulationResult> out = RunMemberBatch(base, o, members, b);
        for (std::size_t i = 0; i < out.size(); ++i) r[b.members[i]] = std::move(out[i]);
      }
    } else {
      for (std::size_t m = 0; m < members.size(); ++m)
        r[m] = Simulate(members[m].Apply(base), members[m].Apply(o));
    }
    benchmark::DoNotOptimize(r.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(members.size()));
}

const bool kRegistered = [] {
  for (const EnsembleConfig& e : Configs()) {
    const std::string n = e.name;
    benchmark::RegisterBenchmark(("Members/" + n + "/scalar").c_str(), BM_MembersScalar, e.config)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Members/" + n + "/lanes:8").c_str(), BM_MembersLanes<8>,
                                 e.config, Arithmetic::kPlain)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Members/" + n + "/lanes:16").c_str(), BM_MembersLanes<16>,
                                 e.config, Arithmetic::kPlain)
        ->Unit(benchmark::kMillisecond);
    if (vector_abi::Available()) {
      benchmark::RegisterBenchmark(("Members/" + n + "/vector:8").c_str(), BM_MembersLanes<8>,
                                   e.config, Arithmetic::kVector)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("Members/" + n + "/vector:16").c_str(), BM_MembersLanes<16>,
                                   e.config, Arithmetic::kVector)
          ->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark(("Ensemble/" + n + "/scalar").c_str(), BM_Ensemble, e.config,
                                 false)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Ensemble/" + n + "/batched").c_str(), BM_Ensemble, e.config,
                                 true)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace obsverify
