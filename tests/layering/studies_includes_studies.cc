// Must compile: the positive control of solvers_includes_studies.cc, same header, the layer
// that may see it.
#include "studies/pole_analysis.h"
