// obsverify: numerical verification of observer-based control studies (docs/cli.md).
#include "cli/cli_main.h"

int main(int argc, char** argv) { return obsverify::cli::Main(argc, argv); }
