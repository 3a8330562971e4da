#include "validate/grading.h"

#include <algorithm>
#include <cmath>

namespace puppetry::validate {

void mark_worst(Metric& m, const std::vector<double>& series, int half) {
  if (series.empty()) return;
  const int worst = static_cast<int>(std::max_element(series.begin(), series.end()) - series.begin());
  m.worst_begin = std::max(0, worst - half);
  m.worst_end = std::min(static_cast<int>(series.size()) - 1, worst + half);
}

Metric graded(const std::string& id, const std::string& unit, const std::string& description, double value, double warn,
              double fail) {
  Metric m;
  m.id = id, m.unit = unit, m.description = description, m.value = value, m.warn = warn, m.fail = fail;
  if (fail > 0 && value > fail) m.verdict = Verdict::Fail;
  else if (warn > 0 && value > warn) m.verdict = Verdict::Warn;
  return m;
}

Metric graded_below(const std::string& id, const std::string& unit, const std::string& description, double value, double warn,
                    double fail) {
  Metric m = graded(id, unit, description, value, 0, 0);
  m.warn = warn, m.fail = fail, m.below = true;
  if (fail > 0 && value < fail) m.verdict = Verdict::Fail;
  else if (warn > 0 && value < warn) m.verdict = Verdict::Warn;
  return m;
}

Metric not_applicable(const std::string& id, const std::string& unit, const std::string& description) {
  Metric m = graded(id, unit, description, 0, 0, 0);
  m.applicable = false;
  return m;
}


std::string fmt_cm(double meters) { return std::to_string(static_cast<int>(std::lround(meters * 100))) + " cm"; }

}  // namespace puppetry::validate
