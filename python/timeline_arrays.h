#pragma once
// A trial's timeline for Python: {column: array}, in timeline.csv's column order (sim::TimelineCsv,
// sim/trial_writer.cc; the Python test compares the two). Numbers are float64 arrays (NaN where the
// CSV's cell is empty), flags bool arrays, strings lists of str. The arrays are allocated with the GIL
// and filled without it; the string lists need the GIL to build.

#include <pybind11/pybind11.h>

#include "sim/trial_result.h"

pybind11::dict TimelineArrays(const eyecatch::sim::TrialResult& r);
