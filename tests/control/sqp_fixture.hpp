#pragma once
// Moved: the thesis 4.5 fixture lives in tests/support/thesis_problem.hpp.
#include "support/thesis_problem.hpp"
