#include "studies/spec/study.h"

#include <array>

namespace obsverify {

const StudyRun* Study::FindRun(std::string_view run_id) const {
  for (const StudyRun& r : runs)
    if (r.id == run_id) return &r;
  return nullptr;
}

const DerivedRow* Study::FindDerived(std::string_view row_id) const {
  for (const DerivedRow& d : derived)
    if (d.id == row_id) return &d;
  return nullptr;
}

bool IsRunMetric(std::string_view name, bool has_ensemble) {
  static constexpr std::array<std::string_view, 8> kPlain{
      "ise", "itae", "isc", "saturated_samples", "steps", "eo_sup", "e2_sup", "u_tv"};
  for (std::string_view m : kPlain)
    if (name == m) return true;
  if (!has_ensemble) return false;
  static constexpr std::array<std::string_view, 3> kBase{"ise", "itae", "isc"};
  static constexpr std::array<std::string_view, 6> kStat{"median", "min",    "max",
                                                         "mean",   "stddev", "spread"};
  for (std::string_view b : kBase)
    for (std::string_view s : kStat)
      if (name.size() == b.size() + 1 + s.size() && name.starts_with(b) && name[b.size()] == '.' &&
          name.ends_with(s))
        return true;
  return false;
}

}  // namespace obsverify
