// docs/parameters.md, generated: every registered model's parameter table, the solver options'
// and the round-off keys' (models/parameter_docs.h). tests/parameter_table_test.cc compares the
// file with this text.
#pragma once

#include <string>

namespace obsverify::reports {

std::string ParametersDocument();

}  // namespace obsverify::reports
