#include "cli/cli_main.h"

#include <cstdio>
#include <exception>
#include <ios>
#include <iostream>
#include <locale>
#include <string>
#include <string_view>
#include <vector>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/model_options.h"
#include "cli/mpi_session.h"
#include "io/signal_cleanup.h"
#include "studies/job_exchange.h"

namespace {

std::string OneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// A standard stream as a fresh process has it (no error flag, the default format) while it
// lives; the caller's format comes back when it goes.
class StreamState {
 public:
  explicit StreamState(std::ostream& s) : stream_(s), saved_(nullptr) {
    saved_.copyfmt(s);
    stream_.flags(std::ios_base::skipws | std::ios_base::dec);
    stream_.precision(6);
    stream_.width(0);
    stream_.fill(' ');
    stream_.imbue(std::locale::classic());
    stream_.clear();
  }
  ~StreamState() {
    stream_.flush();
    stream_.copyfmt(saved_);
    stream_.clear();
  }
  StreamState(const StreamState&) = delete;
  StreamState& operator=(const StreamState&) = delete;

 private:
  std::ostream& stream_;
  std::ios saved_;
};

int Fail(const std::string& what) {
  std::cerr << "obsverify: error: " << OneLine(what) << '\n';
  return obsverify::cli::kExitUsage;
}

// What the command printed must have reached stdout: a full disk or /dev/full is an I/O error
// (exit 1, one line), not a silent exit 0.
int CheckStdout(int code) {
  const std::string why = obsverify::cli::FlushStandardOutput();
  if (why.empty()) return code;
  std::cerr << "obsverify: I/O error: cannot write standard output: " << why << '\n';
  return code != 0 ? code : obsverify::cli::kExitFailure;
}

// Before any command: the refusals of OBSVERIFY_REGISTER_MODEL (a model built against another
// model interface, a name taken), then the model files --model names, whose rows are flags.
int LoadModels(int argc, char** argv) {
  const std::vector<std::string> refused = obsverify::RegistrationErrors();
  for (const std::string& line : refused) Fail(line);
  if (!refused.empty()) return obsverify::cli::kExitUsage;
  const std::vector<std::string_view> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  try {
    obsverify::cli::LoadCommandLineModels(args);
  } catch (const obsverify::cli::UsageError& e) {
    return Fail(e.what());
  }
  return 0;
}

// `mpi` is null in process (MainInProcess): one rank, which runs every command.
int Run(int argc, char** argv, obsverify::cli::MpiSession* mpi) {
  using namespace obsverify::cli;
  if (const int status = LoadModels(argc, argv); status != 0) return status;
  CLI::App app{"obsverify: numerical verification of observer-based control studies"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show every subcommand's options");
  Action action;
  RegisterSimulate(app, &action);
  RegisterPoles(app, &action);
  RegisterGains(app, &action);
  RegisterReproduce(app, &action);
  RegisterStudy(app, &action);
  RegisterConverge(app, &action);
  RegisterRoundoff(app, &action);
  RegisterVerify(app, &action);
  RegisterWorkPrecision(app, &action);
  RegisterMap(app, &action);
  RegisterModels(app, &action);
  RegisterRigSynth(app, &action);
  RegisterIdentify(app, &action);
  RegisterReplay(app, &action);
  MakeStrict(&app);  // one number syntax, no swallowed flags (docs/cli.md §1)
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return CheckStdout(app.exit(e));  // the help of the subcommand asked about, exit 0
  } catch (const CLI::CallForAllHelp& e) {
    return CheckStdout(app.exit(e));
  } catch (const CLI::ParseError& e) {
    // CLI::App::exit would print the whole help on some errors; the contract is one line.
    return Fail(e.what());
  }
  try {
    // Under mpirun (docs/mpi.md): the distributed commands run on every rank, the others on
    // rank 0 alone.
    const auto subcommands = app.get_subcommands();
    if (mpi != nullptr &&
        !mpi->Begin(!subcommands.empty() && DistributesCommand(subcommands.front()->get_name())))
      return 0;
    if (!action) return Fail("no subcommand given");
    // An action prints its notes when it has run (cli/cli_util.h WithNotes); what it printed
    // must have reached stdout.
    return CheckStdout(action());
  } catch (const UsageError& e) {
    return Fail(e.what());
  } catch (const IoError& e) {
    std::cerr << "obsverify: I/O error: " << OneLine(e.what()) << '\n';
    return kExitFailure;
  } catch (const obsverify::DistributedStop& e) {
    // A rank failed; rank 0 names it, the others have nothing to add.
    if (*e.what() != '\0') std::cerr << "obsverify: error: " << OneLine(e.what()) << '\n';
    return e.status();
  } catch (const std::exception& e) {
    std::cerr << "obsverify: internal error: " << OneLine(e.what()) << '\n';
    return 1;
  }
}

}  // namespace

int obsverify::cli::Main(int argc, char** argv) {
  // MPI is initialised only when an MPI launcher started the program (cli/mpi_session.h).
  obsverify::cli::MpiSession mpi(&argc, &argv);
  // A signal removes the temporary file of a write in progress and the progress line.
  obsverify::InstallSignalCleanup();
  return mpi.Finish(Run(argc, argv, &mpi));
}

int obsverify::cli::MainInProcess(int argc, char** argv) {
  // What an earlier call may have left: a failed write's error flags, a changed format.
  std::fflush(stdout);
  std::fflush(stderr);
  std::clearerr(stdout);
  std::clearerr(stderr);
  const StreamState out(std::cout), err(std::cerr);
  return Run(argc, argv, nullptr);
}
