// Each subcommand registers its options on the CLI11 app and sets the action to run after a
// successful parse. Actions return the exit code and throw UsageError for bad input.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace obsverify::cli {

using Action = std::function<int()>;

void RegisterSimulate(CLI::App& app, Action* action);
void RegisterPoles(CLI::App& app, Action* action);
void RegisterGains(CLI::App& app, Action* action);
void RegisterReproduce(CLI::App& app, Action* action);
void RegisterStudy(CLI::App& app, Action* action);
void RegisterConverge(CLI::App& app, Action* action);
void RegisterRoundoff(CLI::App& app, Action* action);
void RegisterVerify(CLI::App& app, Action* action);
void RegisterWorkPrecision(CLI::App& app, Action* action);
void RegisterMap(CLI::App& app, Action* action);
// The registered models (cli/models_command.cc); ModelsMarkdown() is what `models --markdown`
// prints, the tables of docs/parameters.md.
void RegisterModels(CLI::App& app, Action* action);
std::string ModelsMarkdown();
// Rig logs (cli/rig_synth_command.cc, cli/identify_command.cc, cli/replay_command.cc).
void RegisterRigSynth(CLI::App& app, Action* action);
void RegisterIdentify(CLI::App& app, Action* action);
void RegisterReplay(CLI::App& app, Action* action);

}  // namespace obsverify::cli
