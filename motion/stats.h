// Small order statistics over plain arrays.
#pragma once
#include <vector>

namespace puppetry::motion {

// The value at `fraction` (0 … 1) of the sorted values, nearest rank below; 0 for none.
double percentile(std::vector<double> values, double fraction);

}  // namespace puppetry::motion
