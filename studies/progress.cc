#include "studies/progress.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "io/signal_cleanup.h"

namespace obsverify {
namespace {

std::string Duration(double s) {
  if (s < 60) return fmt::format("{:.0f} s", std::ceil(s));
  const long total = static_cast<long>(std::ceil(s));
  if (total < 3600) return fmt::format("{} min {} s", total / 60, total % 60);
  return fmt::format("{} h {} min", total / 3600, (total % 3600) / 60);
}

}  // namespace

ProgressLine::ProgressLine(std::string label, long total, Sink sink, Clock clock,
                           double min_interval)
    : label_(std::move(label)),
      total_(total),
      sink_(std::move(sink)),
      clock_(std::move(clock)),
      min_interval_(min_interval) {
  if (sink_ && clock_) start_ = clock_();
  if (!clock_) sink_ = nullptr;
}

ProgressLine ProgressLine::OnStderr(std::string label, long total, bool enabled) {
  if (!enabled) return ProgressLine();
  const auto t0 = std::chrono::steady_clock::now();
  return ProgressLine(
      std::move(label), total,
      [](std::string_view text) {
        // For a signal to erase: while the text is written, at most all of it; then what stays
        // on the line after its last '\r'.
        SetStderrLineWidth(text.size());
        std::fwrite(text.data(), 1, text.size(), stderr);
        std::fflush(stderr);
        const std::size_t cr = text.rfind('\r');
        SetStderrLineWidth(cr == std::string_view::npos ? 0 : text.size() - cr - 1);
      },
      [t0] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      });
}

ProgressLine::~ProgressLine() { Finish(); }

std::string ProgressLine::Format(std::string_view label, long done, long total, double elapsed) {
  std::string s = fmt::format("obsverify: {} {}/{}", label, done, total);
  if (done > 0 && done < total && elapsed > 0)
    s += ", about " + Duration(elapsed * static_cast<double>(total - done) / done) + " left";
  return s;
}

void ProgressLine::Done(long done) {
  if (!sink_) return;
  std::lock_guard lock(mutex_);
  if (finished_) return;
  const double now = clock_();
  if (done < total_ && last_draw_ >= 0 && now - last_draw_ < min_interval_) return;
  last_draw_ = now;
  const std::string text = Format(label_, done, total_, now - start_);
  // Blanks over what is left of a longer previous line.
  std::string line = "\r";
  line.append(text);
  if (width_ > text.size()) line.append(width_ - text.size(), ' ');
  sink_(line);
  width_ = text.size();
}

void ProgressLine::Finish() {
  if (!sink_) return;
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (width_ > 0) {
    std::string line = "\r";
    line.append(width_, ' ');
    line.push_back('\r');
    sink_(line);
  }
  width_ = 0;
}

std::function<void(long)> ProgressLine::Callback() {
  if (!sink_) return {};
  return [this](long done) { Done(done); };
}

}  // namespace obsverify
