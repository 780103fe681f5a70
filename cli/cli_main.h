// The whole command line as a function: obsverify's main, and the main of an executable that
// obsverify_add_executable builds around a user's registered C++ models (docs/cli.md, "Your
// own C++ models"). Every model registered by then (OBSVERIFY_REGISTER_MODEL) is on it.
#pragma once

namespace obsverify::cli {

// Runs one command; the exit status (docs/cli.md §6.2).
int Main(int argc, char** argv);

}  // namespace obsverify::cli
