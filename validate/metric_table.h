// Every metric validate reports, in one table: id, unit, what it measures, its thresholds and how
// they scale with the body. The JSON and HTML reports, `validate --list-metrics` and the README's
// table are all made from it.
#pragma once
#include <string>
#include <vector>

namespace puppetry::validate {

enum class Grading {
  Above,  // lower is better: over `warn` warns, over `fail` fails (0: no such threshold)
  Below,  // higher is better: under `warn` warns, under `fail` fails
  Band,   // a ratio that should be 1: off by more than ×warn warns, ×fail fails
  Info,   // reported, never graded
};

// What a metric's thresholds are multiplied by: nothing, the body's leg (hip height), or the
// speed √(g·leg) of dynamic similarity.
enum class Scale { None, Leg, FroudeSpeed };
const char* scale_name(Scale scale);  // "", "leg", "√(g·leg)"

struct MetricSpec {
  const char* id;
  const char* group;        // kinematic, dynamic, simulation, gait, comparison
  const char* unit;
  const char* description;
  Grading grading;
  double warn, fail;        // in `unit`, or in units of `scale`
  Scale scale;
};

const std::vector<MetricSpec>& metric_table();
// Throws std::out_of_range for an id not in the table (a programming error, not bad input).
const MetricSpec& metric_spec(const std::string& id);
// The table as Markdown, one row per metric.
std::string metric_table_markdown();

}  // namespace puppetry::validate
