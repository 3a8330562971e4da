// Validation reports: report.json (verdict, every metric with unit, thresholds, verdict, source
// value and worst window) and a self-contained report.html (verdict table, SVG plots, strip).
#pragma once
#include <string>
#include <vector>

#include "validate/plausibility.h"
#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::validate {

struct ReportInfo {
  std::string clip, creature, source;  // names shown in the report
  int dropped_leading_frames = 0;      // frames cut from the clip's start before the analysis (a jump)
  std::string floor = "detect";        // the floor mode it was read with (motion::Floor::name())
  double detected_floor_m = 0;         // where the detected floor lies from the file's own zero
  std::string floor_tilt = "";         // the floor's tilt in the file and what was done (motion::floor_tilt_text)
  double floor_tilt_deg = -1;          // the fitted tilt, negative when it could not be fitted
  bool floor_levelled = false;
  std::string unit_doubt = "";         // why the detected length unit may be wrong ("" when sure or given)
  // The body seen: a contact sheet (PNG bytes) and what it shows, or why there is none.
  std::string sheet_png = "", sheet_caption = "", sheet_missing = "";  // initialised: the tests brace-initialise the first fields
};

std::string report_json(const ClipAnalysis& analysis, const ReportInfo& info);
// `motion` and `roles` draw the stick-figure strip.
std::string report_html(const ClipAnalysis& analysis, const ReportInfo& info, const motion::Motion& motion,
                        const motion::Roles& roles);

// A batch's index.html: one row per clip, linking `link` (its report.html), with its verdict, length,
// the metrics that warn or fail, and a few headline values. A clip that could not be analysed has
// `error` set instead.
struct IndexRow {
  std::string name, link, error;
  const ClipAnalysis* analysis = nullptr;
};
std::string index_html(const std::string& title, const std::vector<IndexRow>& rows);

// The search's servo-target offsets, so that a viewer can replay its rollout exactly:
// search_offsets.bin beside the report ("PUPPETRY-OFFSETS 1\n", frames and actuators on a line,
// then the doubles, little-endian).
std::string search_offsets_file(const SearchOutcome& search);
// Throws motion::Error naming the file when it is not such a file, is cut short, or holds NaN.
SearchOutcome read_search_offsets(const std::string& path, int* frames);

}  // namespace puppetry::validate
