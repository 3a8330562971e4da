// Building graded metrics: thresholds into verdicts, worst windows, metrics with nothing to
// measure. Shared by the files that compute metrics; not a user API.
#pragma once
#include <string>
#include <vector>

#include "validate/plausibility.h"

namespace puppetry::validate {

// Lower is better: a value over `warn` warns, over `fail` fails (0: no such threshold).
Metric graded(const std::string& id, const std::string& unit, const std::string& description, double value, double warn,
              double fail);
// Higher is better: a value under `warn` warns, under `fail` fails.
Metric graded_below(const std::string& id, const std::string& unit, const std::string& description, double value, double warn,
                    double fail);
// Nothing to measure in this clip: reported, never graded.
Metric not_applicable(const std::string& id, const std::string& unit, const std::string& description);
// The window of ±`half` frames around the worst (largest) frame of a per-frame series.
void mark_worst(Metric& metric, const std::vector<double>& series, int half);

std::string fmt_cm(double meters);  // "8 cm"

}  // namespace puppetry::validate
