// Runs a program with an argument vector, never through a shell: no user text (an output
// folder named "r';touch x;'", a name starting with '-') can become a command.
#pragma once

#include <string>
#include <vector>

namespace obsverify::reports {

struct ProcessResult {
  bool started = false;  // the program was found and executed
  int exit_status = -1;  // its exit status; -1 when it did not exit normally
  std::string error;     // why it did not start or did not exit normally
  bool ok() const { return started && exit_status == 0; }
};

// argv[0] is looked up in PATH. The child runs in `working_dir` (empty: the current one), with
// stdin from /dev/null and stdout/stderr to the given files (empty: /dev/null; relative paths
// are relative to working_dir).
ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& working_dir = "",
                         const std::string& stdout_path = "", const std::string& stderr_path = "");

// An executable file `name` in one of PATH's folders.
bool FoundInPath(const std::string& name);

}  // namespace obsverify::reports
