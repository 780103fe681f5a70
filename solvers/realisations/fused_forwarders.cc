// The pinned functions the fused objects call (solvers/realisations/simulate_fused.cc). This is a
// pinned translation unit: it defines obsverify_fused::GridSteps and the rest by calling the pinned
// obsverify:: ones, so that the step grid is the pinned one (both realisations take the same
// steps) and the text code of the messages is not compiled a second time with the fused
// instruction set. The declarations are the fused side's, written out: a change of signature on
// either side fails the link.
#include <array>
#include <string>
#include <string_view>

#include "models/field_message.h"
#include "solvers/simulation_options.h"

namespace obsverify_fused {

long GridSteps(double t, double h) { return obsverify::GridSteps(t, h); }
long KickStep(double t, double h) { return obsverify::KickStep(t, h); }
std::string DivergenceMessage(double bound) { return obsverify::DivergenceMessage(bound); }

std::string FieldMessage(std::string_view f, double v, std::string_view p) {
  return obsverify::FieldMessage(f, v, p);
}
std::string FieldMessage(std::string_view f, const std::array<double, 2>& v, std::string_view p) {
  return obsverify::FieldMessage(f, v, p);
}
std::string FieldMessage(std::string_view f, std::string_view v, std::string_view p) {
  return obsverify::FieldMessage(f, v, p);
}
std::string FieldMessage(std::string_view f, std::string_view p) {
  return obsverify::FieldMessage(f, p);
}

}  // namespace obsverify_fused
