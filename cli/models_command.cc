// obsverify models: every registered model with what it declares (docs/cli.md, "models").
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "models/parameter_docs.h"
#include "reports/parameter_document.h"
#include "solvers/systems/model_registry.h"

namespace obsverify::cli {
namespace {

std::string Joined(const std::vector<std::string_view>& words) {
  std::string out;
  for (std::string_view w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

std::string CapabilityList(const ModelCapabilities& c) {
  std::vector<std::string_view> on;
  if (c.switching_surfaces) on.push_back("switching surfaces");
  if (c.sliding) on.push_back("sliding");
  if (c.sampled) on.push_back("sampled");
  if (c.realisations) on.push_back("realisations");
  if (c.jacobian) on.push_back("jacobian");
  return on.empty() ? "none" : Joined(on);
}

nlohmann::json Bound(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json RowJson(const ParameterRow& r) {
  return {{"name", r.name},
          {"key", r.key},
          {"flag", "--" + std::string(r.flag)},
          {"type", ParameterTypeName(r.type)},
          {"default", r.default_text},
          {"unit", r.unit},
          {"help", r.help},
          {"schemes", r.schemes},
          {"choices", r.choices},
          {"axis", r.axis},
          {"required", r.required},
          {"min", Bound(r.min)},
          {"max", Bound(r.max)},
          {"positive", r.positive}};
}

nlohmann::json ModelJson(const Model& m) {
  nlohmann::json j;
  j["name"] = m.name;
  j["description"] = m.description;
  j["schemes"] = m.schemes;
  j["states"] = nlohmann::json::array();
  for (const StateInfo& s : m.states)
    j["states"].push_back({{"name", s.name}, {"kickable", s.kickable}, {"help", s.help}});
  j["outputs"] = m.outputs;
  j["metrics"] = nlohmann::json::array();
  for (const MetricInfo& x : m.metrics)
    j["metrics"].push_back({{"name", x.name}, {"unit", x.unit}, {"help", x.help}});
  j["invariant"] = m.invariant
                       ? nlohmann::json{{"text", m.invariant->text}, {"help", m.invariant->help}}
                       : nlohmann::json();
  const ModelCapabilities& c = m.capabilities;
  j["capabilities"] = {{"switching_surfaces", c.switching_surfaces},
                       {"sliding", c.sliding},
                       {"sampled", c.sampled},
                       {"realisations", c.realisations},
                       {"jacobian", c.jacobian}};
  j["parameters"] = nlohmann::json::array();
  for (const ParameterRow& r : m.parameters) j["parameters"].push_back(RowJson(r));
  return j;
}

void PrintText(const Model& m) {
  fmt::print("{}: {}\n", m.name, m.description);
  fmt::print("  schemes: {}\n", Joined(m.schemes));
  std::string states;
  for (const StateInfo& s : m.states) {
    if (!states.empty()) states += ", ";
    states += std::string(s.name) + (s.kickable ? " (kickable)" : "");
  }
  fmt::print("  states: {}\n", states);
  fmt::print("  outputs: {}\n", m.outputs.empty() ? "none" : Joined(m.outputs));
  fmt::print("  metrics:\n");
  for (const MetricInfo& x : m.metrics)
    fmt::print("    {:<12} {:<8} {}\n", x.name, x.unit.empty() ? "-" : x.unit, x.help);
  if (m.invariant) fmt::print("  invariant: {} ({})\n", m.invariant->text, m.invariant->help);
  fmt::print("  capabilities: {}\n", CapabilityList(m.capabilities));
  fmt::print("  parameters:\n");
  for (const ParameterRow& r : m.parameters) {
    std::string def(r.default_text.empty() ? (r.required ? "required" : "-") : r.default_text);
    std::string help(r.help);
    if (r.type == ParameterType::kChoice) help += " (" + std::string(r.choices) + ")";
    if (!r.schemes.empty()) help += " [" + std::string(r.schemes) + " only]";
    fmt::print("    --{:<12} {:<10} {:<6} {}\n", r.flag, def, r.unit.empty() ? "-" : r.unit, help);
  }
}

}  // namespace

std::string ModelsMarkdown() { return reports::ParametersDocument(); }

namespace {

// One model's section of the Markdown document: its description and its parameter table.
std::string ModelMarkdown(const Model& m) {
  std::string out = "## Model `" + std::string(m.name) + "`\n\n" + std::string(m.description);
  if (!m.schemes.empty()) out += "; schemes: " + Joined(m.schemes);
  return out + ".\n\n" + ParameterTableMarkdown(m.parameters);
}

// The models to describe: every registered one, or the one --model names (a name or a model
// file's path, relative to the working directory).
std::vector<const Model*> Described(const std::optional<std::string>& model) {
  if (!model) return {Models().begin(), Models().end()};
  std::string error;
  const Model* m = ResolveModel(*model, "", &error);
  if (m == nullptr) throw UsageError("--model: " + error);
  return {m};
}

}  // namespace

void RegisterModels(CLI::App& app, Action* action) {
  struct Args {
    bool json = false;
    bool markdown = false;
    std::optional<std::string> model;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "models", "List the registered models with their parameters, defaults and units");
  sub->add_flag("--json", args->json, "Print one JSON object instead of text");
  sub->add_flag("--markdown", args->markdown,
                "Print the parameter tables of docs/parameters.md (Markdown)");
  sub->add_option("--model", args->model,
                  "Describe this model alone: a name, or a model file's path");
  sub->callback([args, action] {
    *action = [args] {
      if (args->json && args->markdown)
        throw UsageError("--json and --markdown exclude each other");
      const std::vector<const Model*> models = Described(args->model);
      if (args->markdown) {
        fmt::print("{}", args->model ? ModelMarkdown(*models.front()) : ModelsMarkdown());
        return 0;
      }
      if (args->json) {
        nlohmann::json j;
        j["models"] = nlohmann::json::array();
        for (const Model* m : models) j["models"].push_back(ModelJson(*m));
        PrintJson(j);
        return 0;
      }
      bool first = true;
      for (const Model* m : models) {
        if (!first) fmt::print("\n");
        first = false;
        PrintText(*m);
      }
      return 0;
    };
  });
}

}  // namespace obsverify::cli
