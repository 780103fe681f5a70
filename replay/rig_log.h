// Rig logs (docs/model.md §5, docs/rig_log_format.md): CSV with "# key: value" metadata lines, a
// header row with at least t, counts, duty (optionally ref) and one row per sample.
//
// The reader is strict and fast: the whole file is read at once and parsed with from_chars,
// columns are stored as plain vectors. Anything malformed throws RigLogError with one line
// "<file>:<line>: <what>" and no partial result: an empty file, a missing column, a
// non-numeric or non-finite cell, a cell count that differs from the header, time that does
// not increase or does not advance by sample_period, and metadata values that are impossible
// (sample_period <= 0, counts_per_rev <= 0, ...).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "models/loop_config.h"
#include "models/reference.h"

namespace obsverify {

// Bounds on what a log may hold, so that a malformed or hostile file is refused before it
// costs memory or time (docs/rig_log_format.md). The file size is bounded by kMaxRigLogBytes
// (io/input_file.h).
inline constexpr std::size_t kMaxRigLogColumns = 256;         // header columns
inline constexpr std::size_t kMaxRigLogLineBytes = 64 << 10;  // one line, 64 KiB
inline constexpr std::size_t kMaxRigLogMetadata = 1000;       // "# key: value" lines

class RigLogError : public std::runtime_error {
 public:
  RigLogError(const std::string& what, long line) : std::runtime_error(what), line_(line) {}
  long line() const { return line_; }  // 1-based physical line, 0 if not tied to a line

 private:
  long line_;
};

struct RigLogMetaEntry {
  std::string key;
  std::string value;
  long line = 0;  // where it was read (0 when built in memory)
};

// Metadata: every entry as written (file order, unknown keys kept) and the known keys parsed
// and checked. Build it with FromEntries, which applies the same checks as the reader.
struct RigLogMetadata {
  std::vector<RigLogMetaEntry> entries;

  double sample_period = 0;               // s, required, > 0
  double counts_per_rev = 0;              // required, > 0 (8384 on the paper's rig)
  double latency = 0;                     // s, >= 0, a whole number of sample periods
  std::optional<std::string> experiment;  // identification | tracking
  std::optional<double> phase_b_start;    // s: identification logs, start of Phase B
  // Plant (tanh model) parameters, if known.
  std::optional<double> J, b, c, vt;
  // Controller of a tracking log.
  std::optional<Scheme> scheme;
  std::optional<ReferenceKind> reference;
  std::optional<double> kp, kv, L, nu, k1;
  std::optional<std::array<double, 2>> gamma, thh_0, prior;

  // Throws RigLogError naming the entry's line (or header_line for a missing required key).
  static RigLogMetadata FromEntries(std::vector<RigLogMetaEntry> entries, std::string_view name,
                                    long header_line = 0);
  const std::string* Find(std::string_view key) const;
  long latency_samples() const;
};

// Encoder counts to rad. The synthesiser and every reader use this one expression, so a
// position computed on the "rig" and recomputed from its log agree bit for bit.
inline double CountsToRadians(std::int64_t counts, double counts_per_rev) {
  return static_cast<double>(counts) * (2.0 * 3.14159265358979323846 / counts_per_rev);
}

struct RigLogColumn {
  std::string name;
  std::vector<double> values;
};

struct RigLog {
  RigLogMetadata meta;
  std::vector<double> t;             // s, strictly increasing by sample_period
  std::vector<std::int64_t> counts;  // encoder counts
  std::vector<double> duty;          // applied input (duty in [-1, 1] on the paper's rig)
  std::vector<double> ref;           // rad; empty when the log has no ref column
  std::vector<RigLogColumn> extra;   // any further numeric columns, kept in order

  std::size_t size() const { return t.size(); }
  bool has_ref() const { return !ref.empty(); }
  double radians_per_count() const;
  // Encoder position in rad: counts * 2 pi / counts_per_rev.
  std::vector<double> PositionRad() const;
};

// Parses a whole log held in memory; name is used in error messages.
RigLog ParseRigLog(std::string_view text, std::string_view name);
// Reads and parses a file (unreadable file: RigLogError with line 0).
RigLog ReadRigLog(const std::string& path);

// The exact text of a log: metadata entries, header, rows. Doubles are written in their
// shortest round-trip form, so reading the text back gives the same numbers bit for bit.
std::string FormatRigLog(const RigLog& log);
// Writes FormatRigLog to path via a unique temporary file and a rename (io/atomic_file.h):
// nothing is half-written, no other file is touched, a symbolic link is written through.
// Throws FileWriteError (a std::runtime_error) if the file cannot be written.
void WriteRigLog(const RigLog& log, const std::string& path);

}  // namespace obsverify
