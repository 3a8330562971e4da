// Validation reports: report.json (verdict, every metric with unit, thresholds, verdict, source
// value and worst window) and a self-contained report.html (verdict table, SVG plots, strip).
#pragma once
#include <string>

#include "metrics/plausibility.h"
#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::metrics {

struct ReportInfo {
  std::string clip, creature, source;  // names shown in the report
};

std::string report_json(const ClipAnalysis& analysis, const ReportInfo& info);
// `motion` and `roles` draw the stick-figure strip.
std::string report_html(const ClipAnalysis& analysis, const ReportInfo& info, const motion::Motion& motion,
                        const motion::Roles& roles);

}  // namespace puppetry::metrics
