#include "validate/grading.h"

#include "validate/metric_table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace puppetry::validate {

void mark_worst(Metric& m, const std::vector<double>& series, int half) {
  if (series.empty()) return;
  const int worst = static_cast<int>(std::max_element(series.begin(), series.end()) - series.begin());
  m.worst_begin = std::max(0, worst - half);
  m.worst_end = std::min(static_cast<int>(series.size()) - 1, worst + half);
}

namespace {

Metric from_table(const std::string& id, const std::string& detail) {
  const MetricSpec& spec = metric_spec(id);
  Metric m;
  m.id = id, m.unit = spec.unit;
  m.description = spec.description + (detail.empty() ? std::string() : " (" + detail + ")");
  return m;
}

}  // namespace

Metric grade(const std::string& id, double value, const std::string& detail, double leg_m) {
  const MetricSpec& spec = metric_spec(id);
  if (spec.scale != Scale::None && !(leg_m > 0)) throw std::logic_error("grade: " + id + " needs the body's leg length");
  const double scale = spec.scale == Scale::Leg ? leg_m : spec.scale == Scale::FroudeSpeed ? std::sqrt(9.81 * leg_m) : 1.0;
  Metric m = from_table(id, detail);
  m.value = value;
  switch (spec.grading) {
    case Grading::Above:
      m.warn = spec.warn * scale, m.fail = spec.fail * scale;
      if (m.fail > 0 && value > m.fail) m.verdict = Verdict::Fail;
      else if (m.warn > 0 && value > m.warn) m.verdict = Verdict::Warn;
      break;
    case Grading::Below:
      m.warn = spec.warn * scale, m.fail = spec.fail * scale, m.below = true;
      if (m.fail > 0 && value < m.fail) m.verdict = Verdict::Fail;
      else if (m.warn > 0 && value < m.warn) m.verdict = Verdict::Warn;
      break;
    case Grading::Band: {
      const double off = std::abs(std::log(std::max(value, 1e-9)));
      m.verdict = off > std::log(spec.fail) ? Verdict::Fail : off > std::log(spec.warn) ? Verdict::Warn : Verdict::Pass;
      break;
    }
    case Grading::Info:
      break;
  }
  return m;
}

Metric not_applicable(const std::string& id, const std::string& detail) {
  Metric m = from_table(id, detail);
  m.applicable = false;
  return m;
}

std::string fmt_cm(double meters) { return std::to_string(static_cast<int>(std::lround(meters * 100))) + " cm"; }

}  // namespace puppetry::validate
