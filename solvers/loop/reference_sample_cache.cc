#include "solvers/loop/reference_sample_cache.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "solvers/simulation_options.h"

namespace obsverify {

ReferenceSampleCache& ReferenceSampleCache::Shared() {
  static ReferenceSampleCache cache;
  return cache;
}

std::size_t ReferenceSampleCache::PredictedBytes(ReferenceKind kind, double h, long n) {
  const double points = static_cast<double>(n) + 1.0;
  // The paper's reference is in full only before kPaperExpZero (models/reference.h), 2 bits a
  // point after it; the multisine in full everywhere.
  const double full = kind == ReferenceKind::kPaper
                          ? std::min(points, std::ceil(reference_internal::kPaperExpZero / h) + 2.0)
                          : points;
  const double bytes =
      full * sizeof(ReferenceSample) + points / 4.0 + 64.0 + sizeof(ReferenceSamples);
  return bytes < 1e18 ? static_cast<std::size_t>(bytes) : ~std::size_t{0};
}

std::shared_ptr<const ReferenceSamples> ReferenceSampleCache::Get(ReferenceKind kind, double h,
                                                                  long n, Build build) {
  const Key key{static_cast<int>(kind), std::bit_cast<std::uint64_t>(h), n};
  std::shared_ptr<Entry> entry;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!(h > 0) || n < 0 || PredictedBytes(kind, h, n) > budget_) {
      ++counters_.refused;
      return nullptr;
    }
    std::shared_ptr<Entry>& slot = entries_[key];
    if (slot == nullptr) slot = std::make_shared<Entry>();
    slot->last_use = ++clock_;
    if (++slot->requests == 1 && build == Build::kOnSecondRequest) {
      ++counters_.deferred;
      return nullptr;
    }
    if (slot->requests > 1) ++counters_.hits;
    entry = slot;
  }
  // Built outside the cache's lock: other grids are not held up, runs of this one wait here.
  bool built = false;
  std::call_once(entry->once, [&] {
    auto table = ReferenceSamples::Build(Reference(kind), h, n);
    if (table) entry->table = std::make_shared<const ReferenceSamples>(std::move(*table));
    built = true;
  });
  if (built) {
    std::lock_guard<std::mutex> lock(mu_);
    ++counters_.builds;
    // The entry may have been dropped meanwhile (Clear()); then it is not counted. bytes is
    // written and read under the lock only.
    auto it = entries_.find(key);
    if (it != entries_.end() && it->second == entry && entry->table != nullptr) {
      entry->bytes = entry->table->Bytes();
      counters_.bytes += entry->bytes;
      Evict(key);
    }
  }
  return entry->table;
}

void ReferenceSampleCache::Evict(const Key& keep) {
  while (counters_.bytes > budget_) {
    auto oldest = entries_.end();
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      // Only built entries count and can go (one being built is held by its builder).
      if (it->first == keep || it->second->bytes == 0) continue;
      if (oldest == entries_.end() || it->second->last_use < oldest->second->last_use) oldest = it;
    }
    if (oldest == entries_.end()) return;
    counters_.bytes -= oldest->second->bytes;
    entries_.erase(oldest);
  }
}

ReferenceSampleCache::Counters ReferenceSampleCache::counters() const {
  std::lock_guard<std::mutex> lock(mu_);
  return counters_;
}

void ReferenceSampleCache::SetBudget(std::size_t budget_bytes) {
  std::lock_guard<std::mutex> lock(mu_);
  budget_ = budget_bytes;
  Evict(Key{-1, 0, -1});
}

void ReferenceSampleCache::Clear() {
  std::lock_guard<std::mutex> lock(mu_);
  entries_.clear();
  counters_.bytes = 0;
}

std::shared_ptr<const ReferenceSamples> EulerGridSamples(ReferenceKind kind, double h, double T) {
  return ReferenceSampleCache::Shared().Get(kind, h, GridSteps(T, h),
                                            ReferenceSampleCache::Build::kOnSecondRequest);
}

}  // namespace obsverify
