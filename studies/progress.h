// A progress line for long work (a map, verify, reproduce, a study): "obsverify: map 12/36,
// about 4 s left", redrawn in place with '\r' and cleared at the end, or by the signal that
// ends the run (io/signal_cleanup.h). It is shown only where the caller says so (the CLI:
// stderr is a terminal and --no-progress was not given), never on stdout, so it cannot change
// what a command prints.
#pragma once

#include <functional>
#include <mutex>
#include <string>
#include <string_view>

namespace obsverify {

class ProgressLine {
 public:
  using Clock = std::function<double()>;               // seconds, monotonic
  using Sink = std::function<void(std::string_view)>;  // receives the raw text ("\r...")

  // A line that writes nothing (progress not wanted).
  ProgressLine() = default;
  // `label` names the work ("simulations", "map isc_ratio"); `total` jobs are expected.
  // Redraws at most every `min_interval` seconds, and always for the last job.
  ProgressLine(std::string label, long total, Sink sink, Clock clock, double min_interval = 0.2);
  // On stderr with the steady clock when `enabled`; a line that writes nothing otherwise.
  static ProgressLine OnStderr(std::string label, long total, bool enabled);

  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ProgressLine(ProgressLine&&) = delete;
  ProgressLine& operator=(ProgressLine&&) = delete;
  ~ProgressLine();  // clears the line if Finish() was not called

  bool enabled() const { return static_cast<bool>(sink_); }
  // `done` jobs are complete (ParallelFor's on_done); safe to call from any thread.
  void Done(long done);
  // Erases the line (overwrites it with blanks and returns the cursor); idempotent.
  void Finish();
  // A callback for ParallelFor's on_done: empty when the line is disabled.
  std::function<void(long)> Callback();

  // The text of the line: "obsverify: <label> <done>/<total>" and, once an estimate exists,
  // ", about <t> left" (linear in the jobs done so far).
  static std::string Format(std::string_view label, long done, long total, double elapsed);

 private:
  std::string label_;
  long total_ = 0;
  Sink sink_;
  Clock clock_;
  double min_interval_ = 0.2;
  double start_ = 0, last_draw_ = -1;
  std::size_t width_ = 0;  // characters of the line drawn last (0: nothing on screen)
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace obsverify
