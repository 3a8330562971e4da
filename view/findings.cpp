#include "view/findings.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "motion/error.h"
#include "validate/metric_table.h"

namespace puppetry::view {

Findings findings_of(const validate::ClipAnalysis& a, const std::string& origin) {
  Findings out;
  out.verdict = validate::verdict_name(a.verdict);
  out.origin = origin;
  for (const validate::Metric& m : a.metrics) {
    Finding f{m.id, m.unit, m.applicable ? validate::verdict_name(m.verdict) : "n/a", m.description, m.value};
    if (m.verdict != validate::Verdict::Pass) f.begin = m.worst_begin, f.end = m.worst_end;
    out.metrics.push_back(f);
  }
  out.fall_frame = a.fall.end;
  return out;
}

Findings read_findings(const std::string& path, double frame_time_s) {
  std::ifstream in(path);
  if (!in) throw motion::Error(path + ": cannot read the report");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw motion::Error(path + ": not JSON (" + e.what() + ")");
  }
  auto field = [&](const nlohmann::json& o, const char* name) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(name)) throw motion::Error(path + ": no \"" + name + "\" field: not a Puppetry report.json");
    return o.at(name);
  };
  Findings out;
  out.origin = path;
  try {
    out.verdict = field(j, "verdict").get<std::string>();
    for (const auto& [id, m] : field(j, "metrics").items()) {
      Finding f;
      f.id = id;
      f.unit = field(m, "unit").get<std::string>();
      f.verdict = field(m, "verdict").get<std::string>();
      f.description = m.value("description", "");
      f.value = m.at("value").is_number() ? m.at("value").get<double>() : std::nan("");
      if (m.contains("worst_window_s")) {
        f.begin = static_cast<int>(std::lround(m["worst_window_s"][0].get<double>() / frame_time_s));
        f.end = static_cast<int>(std::lround(m["worst_window_s"][1].get<double>() / frame_time_s));
      }
      out.metrics.push_back(f);
    }
    // JSON objects come back sorted by key: put them in the metric table's order, as reports list them.
    auto rank = [](const std::string& id) {
      const std::vector<validate::MetricSpec>& table = validate::metric_table();
      for (size_t i = 0; i < table.size(); ++i)
        if (id == table[i].id) return i;
      return table.size();
    };
    std::stable_sort(out.metrics.begin(), out.metrics.end(), [&](const Finding& a, const Finding& b) { return rank(a.id) < rank(b.id); });
    if (j.contains("simulation") && j["simulation"].contains("unassisted_fall_s")) {
      out.fall_frame = static_cast<int>(std::lround(j["simulation"]["unassisted_fall_s"].get<double>() / frame_time_s));
    }
  } catch (const nlohmann::json::exception& e) {
    throw motion::Error(path + ": a field of the wrong type (" + e.what() + ")");
  }
  return out;
}

}  // namespace puppetry::view
