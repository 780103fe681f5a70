#include "solvers/systems/file_model_tap.h"

#include <cmath>

namespace obsverify {

FileModelTap::FileModelTap(const FileSystemCore* system, const ModelRecording* recording)
    : system_(system),
      user_(recording != nullptr && recording->sink ? recording : nullptr),
      every_(user_ != nullptr ? user_->every : 0),
      invariant_(system->file().invariant.has_value()),
      outputs_(system->file().outputs.size()) {}

void FileModelTap::operator()(const BasicTrajectorySample<FileOutputs>& s) {
  if (invariant_) {
    if (s.out.on_invariant && std::isnan(reached_at_)) reached_at_ = s.t;
    if (!std::isnan(reached_at_) && !s.out.on_invariant && std::isnan(departed_at_))
      departed_at_ = s.t;
  }
  if (user_ == nullptr) return;
  if (every_ > 0) {
    if (s.t < next_ - 1e-9 * every_) return;
    while (next_ <= s.t + 1e-9 * every_) next_ += every_;
  }
  system_->OutputsAt(s.out, s.t, s.x.data(), outputs_.data());
  user_->sink(ModelSample{s.t, s.x, outputs_});
}

BasicRecording<FileOutputs> FileModelTap::AsRecording() {
  BasicRecording<FileOutputs> all;
  all.every = 0;
  all.sink = [this](const BasicTrajectorySample<FileOutputs>& s) { (*this)(s); };
  return all;
}

void FileModelTap::Fill(ModelRunResult* r) const {
  r->on_invariant = invariant_ && !std::isnan(reached_at_) && std::isnan(departed_at_);
  r->departed_at = departed_at_;
}

}  // namespace obsverify
