// The name tables of the model layer's enums (models/enum_names.h), apart from their headers so
// that the many files including those do not depend on the tables.
#pragma once

#include "models/enum_names.h"
#include "models/expression_program.h"
#include "models/parameter_table.h"

namespace obsverify {

inline constexpr EnumNames<ExpressionRealisation, 2> kRealisationNames{{
    {ExpressionRealisation::kPlain, "plain"},
    {ExpressionRealisation::kFma, "fma"},
}};
static_assert(NamesAreUnique(kRealisationNames));

inline constexpr EnumNames<ParameterType, 5> kParameterTypeNames{{
    {ParameterType::kReal, "real"},
    {ParameterType::kInteger, "integer"},
    {ParameterType::kBool, "bool"},
    {ParameterType::kChoice, "choice"},
    {ParameterType::kPair, "pair"},
}};
static_assert(NamesAreUnique(kParameterTypeNames));

}  // namespace obsverify
