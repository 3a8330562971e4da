// Building graded metrics: thresholds into verdicts, worst windows, metrics with nothing to
// measure. Shared by the files that compute metrics; not a user API.
#pragma once
#include <string>
#include <vector>

#include "validate/plausibility.h"

namespace puppetry::validate {

// The table's metric `id` (validate/metric_table.h) measured at `value`, graded by its thresholds,
// scaled as the table says by the body's `leg_m` (needed then; throws std::logic_error without it);
// `detail` (may be empty) is added to its description in parentheses.
Metric grade(const std::string& id, double value, const std::string& detail = "", double leg_m = 0);
// Nothing to measure in this clip: reported, never graded.
Metric not_applicable(const std::string& id, const std::string& detail = "");
// The window of ±`half` frames around the worst (largest) frame of a per-frame series.
void mark_worst(Metric& metric, const std::vector<double>& series, int half);

std::string fmt_cm(double meters);  // "8 cm"

}  // namespace puppetry::validate
