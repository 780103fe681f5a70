// A model file (docs/model_files.md): a model declared in TOML (states with initial values,
// parameters with defaults and units, equations x' = expression, named outputs, metrics as
// integrands, optionally the states a round-off ensemble may kick, an invariant and a sliding
// surface), loaded and compiled once into an ExpressionProgram (models/expression_program.h).
// solvers/systems/file_model.h makes it a Model of the registry, runnable on every solver.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "models/expression_program.h"

namespace obsverify {

// Limits of a model file (docs/model_files.md, "Limits"); beyond one the load is refused.
inline constexpr std::size_t kMaxModelFileBytes = 1 << 20;
inline constexpr int kMaxModelStates = 8;  // the solvers are instantiated for 1..8 states
inline constexpr int kMaxModelMetrics = 8;
inline constexpr int kMaxModelParameters = 128;
inline constexpr int kMaxModelOutputs = 256;

struct ModelFileParameter {
  std::string name, unit, help;
  double value = 0;  // the default
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool positive = false;
  int slot = -1;  // the program's input slot
};

struct ModelFileState {
  std::string name, unit, help;
  double initial = 0;
  bool kickable = true;
  int slot = -1;             // input slot of the state
  int derivative_slot = -1;  // slot of its equation's value
};

struct ModelFileOutput {
  std::string name, unit, help;
  int slot = -1;
};

struct ModelFileMetric {
  std::string name, unit, help;
  int integrand_slot = -1;  // the metric is the integral of this slot over [t_from, T]
};

// A first-order sliding surface s = 0 (s an output): every sign(s) is the switch; on the
// surface Filippov's convex combination holds, with sign(s) at its equivalent value.
struct ModelFileSliding {
  std::string surface;  // the output's name
  int surface_slot = -1;
  std::vector<std::int32_t> sites;  // the kSign sites whose argument is the surface
  int project_state = -1;           // the state moved to put the run back on s = 0
};

// The exact invariant: holds where the slots of lhs and rhs are equal, bit for bit.
struct ModelFileInvariant {
  std::string text;  // as written: "eo = 0"
  int lhs_slot = -1, rhs_slot = -1;
};

struct ModelFile {
  std::string path;  // as loaded (canonical), or the source name given to ParseModelFile
  std::string name;  // [model] name: how the registry, claims and the report call it
  std::string description;
  int t_slot = -1;
  std::vector<ModelFileParameter> parameters;
  std::vector<ModelFileState> states;
  std::vector<ModelFileOutput> outputs;
  std::vector<ModelFileMetric> metrics;
  std::optional<ModelFileSliding> sliding;
  std::optional<ModelFileInvariant> invariant;
  ExpressionProgram program;
};

// Reads and compiles `path`. On failure nullptr and a one-line error naming the file, the line
// and the expression: "cart.toml:14: equation x2: unknown symbol 'Fcc' in '(u - Fcc)/m'".
std::shared_ptr<const ModelFile> LoadModelFile(const std::string& path, std::string* error);
// The same from text (tests, the fuzz harness); `source_name` stands for the file in messages.
std::shared_ptr<const ModelFile> ParseModelFile(std::string_view text,
                                                const std::string& source_name, std::string* error);

}  // namespace obsverify
