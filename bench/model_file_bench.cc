// The cost of one right-hand-side evaluation of a model file against the compiled C++ model of
// the same system: examples/own_model/cart.toml as FileSystem<4> (the flat instruction program,
// models/expression_program.h) and own_model::CartLoop (examples/own_model/cart_loop.h), both
// the free field with their metric outputs. The state and time move every iteration so that
// nothing is hoisted out of the loop. docs/performance.md has the measured ratios.
//
//   build/bench/obsverify-bench --benchmark_filter='CartRhs'
#include <benchmark/benchmark.h>

#include <array>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/keep.h"
#include "examples/own_model/cart_loop.h"
#include "models/model_file.h"
#include "solvers/systems/file_system.h"

namespace obsverify {
namespace {

constexpr std::array<double, 4> kStart{0.1, -0.4, 0.12, 0.3};

// A small step through the state space, the same for both models.
void Advance(std::array<double, 4>* x, double* t) {
  for (double& v : *x) v += 1e-9;
  *t += 1e-7;
}

void CartRhsCpp(benchmark::State& state) {
  const own_model::CartLoop cart{own_model::CartParams{}};
  std::array<double, 4> x = kStart, dxdt{};
  double t = 0.5;
  for (auto _ : state) {
    const own_model::CartOutputs out = cart.Evaluate(t, x, &dxdt);
    Keep(out);
    Keep(dxdt);
    Advance(&x, &t);
  }
}
BENCHMARK(CartRhsCpp);

// Runs `file`'s free field at a moving state.
void RunFile(benchmark::State& state, const std::shared_ptr<const ModelFile>& file,
             const std::string& error) {
  if (file == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::vector<double> p;
  for (const ModelFileParameter& q : file->parameters) p.push_back(q.value);
  const FileSystem<4> cart(file.get(), p, ExpressionRealisation::kPlain, kStart);
  std::array<double, 4> x = kStart, dxdt{};
  double t = 0.5;
  for (auto _ : state) {
    const FileOutputs out = cart.Evaluate(t, x, &dxdt);
    Keep(out.metric);
    Keep(dxdt);
    Advance(&x, &t);
  }
  state.counters["instructions"] = file->program.instruction_count(ExpressionRealisation::kPlain);
}

const std::string kCartPath = std::string(OBSVERIFY_SOURCE_DIR) + "/examples/own_model/cart.toml";

void CartRhsFile(benchmark::State& state) {
  std::string error;
  RunFile(state, LoadModelFile(kCartPath, &error), error);
}
BENCHMARK(CartRhsFile);

// The same file with its three squares written as products (e1*e1, u*u, e2*e2, as the C++
// model writes them): what the calls of pow cost.
void CartRhsFileProducts(benchmark::State& state) {
  std::ifstream in(kCartPath);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  for (const char* v : {"e1", "u", "e2"}) {
    const std::string from = std::string(v) + "^2", to = std::string(v) + "*" + v;
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at))
      s.replace(at, from.size(), to);
  }
  std::string error;
  RunFile(state, ParseModelFile(s, "cart.toml", &error), error);
}
BENCHMARK(CartRhsFileProducts);

}  // namespace
}  // namespace obsverify
