// What the front ends (the command line, the Python module) share about failing and noting: the
// error types and the notes of one call.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace obsverify::api {

// Bad input: the command line prints "obsverify: error: <what>" as one line on stderr and exits
// 2; Python raises ValueError.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file the call was asked to write could not be written: the command line prints
// "obsverify: I/O error: <what>" and exits 1 (docs/cli.md §2). Unreadable input files are bad
// input (UsageError).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitUsage = 2;
inline constexpr int kExitFailure = 1;

// Notes ("--nu is used by --scheme sta-bl only") belong to the call that makes them: the
// functions that build a run append to the caller's Notes, and the front end shows them once
// the call has returned (the command line on stderr, Python as warnings), so that an error is
// exactly one line. Nothing is shared between calls (the Python module runs several at once,
// docs/extending.md §7).
using Notes = std::vector<std::string>;

}  // namespace obsverify::api
