#include "io/signal_cleanup.h"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>

namespace obsverify {
namespace {

// A slot is free (0), being filled or emptied (1), or armed (2); the handler reads armed ones.
struct Slot {
  std::atomic<int> state{0};
  char path[PATH_MAX];
};
constexpr int kSlots = 16;
std::array<Slot, kSlots> slots;
std::atomic<std::size_t> line_width{0};
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

void Cleanup(int sig) {
  for (Slot& s : slots)
    if (s.state.load() == 2) ::unlink(s.path);
  std::size_t width = line_width.exchange(0);
  if (width > 0) {
    // "\r", blanks, "\r", in pieces of a fixed buffer.
    static char blanks[256];
    std::memset(blanks, ' ', sizeof blanks);
    [[maybe_unused]] ssize_t n = ::write(STDERR_FILENO, "\r", 1);
    while (width > 0) {
      const std::size_t k = width < sizeof blanks ? width : sizeof blanks;
      n = ::write(STDERR_FILENO, blanks, k);
      width -= k;
    }
    n = ::write(STDERR_FILENO, "\r", 1);
  }
  // Die of the signal: the parent sees the same status as without the handler.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);
}

}  // namespace

void InstallSignalCleanup() {
  for (int sig : kSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = Cleanup;
    sigemptyset(&sa.sa_mask);
    for (int other : kSignals) sigaddset(&sa.sa_mask, other);  // one cleanup at a time
    ::sigaction(sig, &sa, nullptr);
  }
}

RemoveOnSignal::RemoveOnSignal(const std::string& path) {
  if (path.size() >= PATH_MAX) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
    slots[i].state.store(2);
    slot_ = i;
    return;
  }
}

RemoveOnSignal::~RemoveOnSignal() {
  if (slot_ >= 0) slots[slot_].state.store(0);
}

void SetStderrLineWidth(std::size_t width) { line_width.store(width); }

}  // namespace obsverify
