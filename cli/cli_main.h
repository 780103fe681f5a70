// The whole command line as a function: obsverify's main, and the main of an executable that
// obsverify_add_executable builds around a user's registered C++ models (docs/cli.md, "Your
// own C++ models"). Every model registered by then (OBSVERIFY_REGISTER_MODEL) is on it.
#pragma once

namespace obsverify::cli {

// Runs one command; the exit status (docs/cli.md §2).
int Main(int argc, char** argv);

// The same command line inside a process that goes on afterwards (the tests): the result of a
// call depends only on its arguments, never on an earlier call. So it never initialises MPI
// (one rank), installs no signal handler, and starts from clear stdout and stderr states (error
// flags, std::cout and std::cerr formatting, restored on return). It writes through the
// process's stdout and stderr like Main; a caller that captures them redirects fds 1 and 2.
// Model files that --model loads stay registered for the process (solvers/systems/file_model.cc).
int MainInProcess(int argc, char** argv);

}  // namespace obsverify::cli
