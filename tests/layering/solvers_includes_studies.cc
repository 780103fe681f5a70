// Must not compile: solvers/ may not see studies/ (the layer view of obsverify_solvers).
#include "studies/pole_analysis.h"
