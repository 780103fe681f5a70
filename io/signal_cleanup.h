// What the command-line tool undoes when SIGINT, SIGTERM or SIGHUP ends it (docs/cli.md §20):
// the temporary file of a single-file write is removed and a progress line on the terminal is
// erased; then the process dies of the signal as it would have without the handler. Only the
// program installs the handler (Python keeps its own); the registrations are inert without it.
// Everything the handler touches is prepared beforehand, so that it makes only async-signal-safe
// calls (unlink, write, sigaction, raise).
#pragma once

#include <cstddef>
#include <string>

namespace obsverify {

// Installs the handler for SIGINT, SIGTERM and SIGHUP, except for a signal the process was told
// to ignore (nohup). Call once, early in main().
void InstallSignalCleanup();

// While it lives, `path` is removed if a signal ends the process. At most a few paths at once
// (one per file being written); a path longer than PATH_MAX is not registered.
class RemoveOnSignal {
 public:
  explicit RemoveOnSignal(const std::string& path);
  ~RemoveOnSignal();
  RemoveOnSignal(const RemoveOnSignal&) = delete;
  RemoveOnSignal& operator=(const RemoveOnSignal&) = delete;

 private:
  int slot_ = -1;
};

// The progress line's width on stderr (0: nothing drawn); the handler overwrites that many
// characters with blanks.
void SetStderrLineWidth(std::size_t width);

}  // namespace obsverify
