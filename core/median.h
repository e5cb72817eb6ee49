#pragma once
// The median of a set of figures as every report of eyecatch takes it: over the finite values only
// (a trial without a figure gives NaN, which is not a value), the mean of the middle two of an even
// count, NaN when there is none.

#include <vector>

namespace eyecatch {

double Median(std::vector<double> values);

}  // namespace eyecatch
