// JSON of the claims with their verdicts: {"claims": [{"id", "where", "quantity", "published",
// "measured", "verdict", "note", ...}], "summary": {...}}.
#pragma once

#include <nlohmann/json.hpp>

#include "verify/verifier.h"

namespace obsverify::reports {

nlohmann::json ClaimJson(const ClaimResult& r);
nlohmann::json ClaimsJson(const Verification& v);

}  // namespace obsverify::reports
