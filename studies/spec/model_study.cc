#include "studies/spec/model_study.h"

#include "studies/spec/study.h"

namespace obsverify {
namespace {

template <class Spec>
const Spec* FindById(const std::vector<Spec>& specs, std::string_view id) {
  for (const Spec& s : specs)
    if (s.id == id) return &s;
  return nullptr;
}

}  // namespace

const ModelRunSpec* Study::FindModelRun(std::string_view entry_id) const {
  return FindById(model_runs, entry_id);
}
const ModelLadderSpec* Study::FindModelLadder(std::string_view entry_id) const {
  return FindById(model_ladders, entry_id);
}
const ModelMapSpec* Study::FindModelMap(std::string_view entry_id) const {
  return FindById(model_maps, entry_id);
}

}  // namespace obsverify
