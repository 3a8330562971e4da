// What a validation found, as the viewer's panel and timeline show it: each metric's value and
// verdict, and where its worst window lies; the fall. From an analysis in memory or a report.json.
#pragma once
#include <string>
#include <vector>

#include "validate/plausibility.h"

namespace puppetry::view {

struct Finding {
  std::string id, unit, verdict, description;  // verdict "pass", "warn", "fail" or "n/a"
  double value = 0;
  int begin = -1, end = -1;  // frames of the worst window (warn and fail), -1: none
};

struct Findings {
  std::string verdict;          // the clip's; "" when nothing was validated
  std::string origin;           // where they come from ("kinematic checks in the viewer", a report's path)
  std::vector<Finding> metrics;
  int fall_frame = -1;          // the report's unassisted fall; -1: none (or not simulated)
};

Findings findings_of(const validate::ClipAnalysis& analysis, const std::string& origin);
// `frame_time_s` turns the report's windows (seconds) into frames. Throws motion::Error naming the
// file and the field when it is not a Puppetry report.
Findings read_findings(const std::string& report_json, double frame_time_s);

}  // namespace puppetry::view
