// A claim: one checkable statement of the paper (docs/model.md §4; format in docs/study_format.md).
#pragma once

#include <string>
#include <vector>

#include "models/enum_names.h"
#include "studies/spec/measure.h"
#include "studies/spec/published_value.h"
#include "verify/verdict.h"

namespace obsverify {

// What we expect before measuring. `kReproduce` claims are the ones `verify --strict` holds
// us to; the others carry the reason we expect them not to reproduce (or cannot check them).
// kReproduceGeneric and kRealisation are held to their own verdict (docs/model.md §4).
enum class Expectation { kReproduce, kReproduceGeneric, kRealisation, kDiffer, kNotCheckable };
inline constexpr EnumNames<Expectation, 5> kExpectationNames{{
    {Expectation::kReproduce, "reproduce"},
    {Expectation::kReproduceGeneric, "reproduce-generic"},
    {Expectation::kRealisation, "realisation"},
    {Expectation::kDiffer, "differ"},
    {Expectation::kNotCheckable, "not-checkable"},
}};
static_assert(NamesAreUnique(kExpectationNames));
std::string_view ExpectationName(Expectation e);

struct Claim {
  std::string id;
  std::string where;     // "Table 2", "Section 3"
  std::string quantity;  // what the number is
  PublishedValue published;
  Tolerance tolerance;  // kDefault unless the file gives one, with a reason
  Measure measure;      // empty for a claim we cannot measure
  Expectation expect = Expectation::kReproduce;
  std::string reason;  // why it is not expected to reproduce / not checkable
  std::string note;
  // Claims naming the same group are explained jointly by one departure from the invariant
  // (verify/departure_groups.h); empty: none.
  std::string explain_group;
  // Of the form consistency: the claim compares the paper with itself (its measure uses
  // published values only) rather than with our computation.
  bool internal = false;
};

}  // namespace obsverify
