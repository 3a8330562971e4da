// eval-retarget's table (Markdown, for the terminal and bench/README.md) and its page.
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "commands.h"
#include "motion/file_io.h"

namespace puppetry::app {

namespace {

using Json = nlohmann::json;

std::string cell(const Json& mean, const char* key, const char* format) {
  if (!mean.contains(key) || !mean[key].is_number()) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, mean[key].get<double>());
  return buf;
}

struct Column {
  const char* key;
  const char* title;
  const char* format;
};

const std::vector<Column>& truth_columns() {
  static const std::vector<Column> c = {{"mpjpe_percent", "MPJPE % height", "%.1f"}, {"contact_f1", "contact F1", "%.2f"},
                                        {"stride_frequency_error", "stride freq. err.", "%.3f"}, {"speed_error", "speed err.", "%.3f"},
                                        {"cost_s_per_10s", "s per 10 s", "%.3f"}};
  return c;
}

const std::vector<Column>& real_columns() {
  static const std::vector<Column> c = {
      {"contact_correlation", "contact corr.", "%.2f"}, {"stride_frequency_ratio", "stride ratio", "%.2f"},
      {"speed_ratio", "speed ratio", "%.2f"},           {"turn_error_deg", "turn err. °", "%.1f"},
      {"curvature_error", "curv. err.", "%.2f"},        {"foot_slip", "foot slip m/s", "%.3f"},
      {"skate_ratio", "skate", "%.2f"},                 {"penetration", "penetr. m", "%.3f"},
      {"residual_force", "resid. m·g", "%.2f"},         {"survival", "survival", "%.2f"},
      {"realism_ratio", "realism", "%.2f"},             {"frechet", "Fréchet", "%.2f"},
      {"cycle_mpjpe_percent", "cycle % h", "%.1f"},     {"cost_s_per_10s", "s per 10 s", "%.3f"}};
  return c;
}

std::string verdicts(const Json& s) {
  if (!s.contains("verdicts")) return "–";
  const Json& v = s["verdicts"];
  return std::to_string(v.value("pass", 0)) + "/" + std::to_string(v.value("warn", 0)) + "/" + std::to_string(v.value("fail", 0));
}

// direction → method → summary, in first-seen order of directions.
std::vector<std::pair<std::string, std::vector<std::pair<std::string, Json>>>> grouped(const Json& eval) {
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, Json>>>> out;
  for (const auto& [key, s] : eval["summary"].items()) {
    const size_t bar = key.find(" | ");
    const std::string direction = key.substr(0, bar), method = key.substr(bar + 3);
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& d) { return d.first == direction; });
    if (it == out.end()) out.push_back({direction, {}}), it = out.end() - 1;
    it->second.push_back({method, s});
  }
  return out;
}

// One direction's table as text cells: the header, then a row per method.
std::vector<std::vector<std::string>> summary_cells(const std::string& direction,
                                                    const std::vector<std::pair<std::string, Json>>& methods) {
  const bool truth = direction.rfind("pairs", 0) == 0;
  const std::vector<Column>& cols = truth ? truth_columns() : real_columns();
  std::vector<std::vector<std::string>> table(1, {"method", "clips"});
  if (!truth) table[0].push_back("pass/warn/fail");
  for (const Column& c : cols) table[0].push_back(c.title);
  for (const auto& [method, s] : methods) {
    const Json mean = s.value("mean", Json::object());
    std::vector<std::string> row = {method + (s.value("oracle", false) ? " (oracle)" : ""),
                                    std::to_string(s.value("clips", 0)) +
                                        (s.contains("errors") ? " (" + std::to_string(s["errors"].get<int>()) + " errors)" : "")};
    if (!truth) row.push_back(verdicts(s));
    for (const Column& c : cols) row.push_back(cell(mean, c.key, c.format));
    table.push_back(row);
  }
  return table;
}

}  // namespace

std::string eval_table(const Json& eval) {
  std::string md;
  for (const auto& [direction, methods] : grouped(eval)) {
    const bool truth = direction.rfind("pairs", 0) == 0;
    md += "\n" + direction + (truth ? " (held-out procedural pairs: the truth is the pair's other clip)" : "") + "\n\n";
    const std::vector<std::vector<std::string>> table = summary_cells(direction, methods);
    for (size_t r = 0; r < table.size(); ++r) {
      md += "|";
      for (const std::string& c : table[r]) md += " " + c + " |";
      md += "\n";
      if (r == 0) {
        md += "|";
        for (size_t i = 0; i < table[0].size(); ++i) md += "---|";
        md += "\n";
      }
    }
  }
  return md;
}

std::string eval_html(const Json& eval) {
  std::string html =
      "<!doctype html><html><head><meta charset=utf-8><title>eval-retarget</title><style>"
      "body{font:14px sans-serif;margin:2em}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;"
      "padding:3px 8px;text-align:right}th{background:#f3f3f3}td:first-child{text-align:left}.fail{color:#b00}.warn{color:#b70}"
      "img{width:48%;border:1px solid #eee;margin:2px}</style></head><body><h1>Retargeting methods judged</h1>";
  html += "<p>Data: " + motion::xml_escape(eval["data"].get<std::string>()) + "; tracking rollouts " +
          (eval["simulated"].get<bool>() ? "on" : "off (survival not measured: run with --sim)") +
          ". Columns are defined in the README (eval-retarget). The <code>gait</code> method regenerates the procedural truth: "
          "its ground-truth row is an oracle.</p>";
  for (const auto& [direction, methods] : grouped(eval)) {
    const bool truth = direction.rfind("pairs", 0) == 0;
    html += "<h2>" + motion::xml_escape(direction) + "</h2><table>";
    const std::vector<std::vector<std::string>> table = summary_cells(direction, methods);
    for (size_t r = 0; r < table.size(); ++r) {
      const char* tag = r == 0 ? "th" : "td";
      html += "<tr>";
      for (const std::string& c : table[r]) html += std::string("<") + tag + ">" + motion::xml_escape(c) + "</" + tag + ">";
      html += "</tr>";
    }
    html += "</table>";
    if (truth) continue;
    // Clips worst first (fail, warn, pass), each with its report and every method's strip.
    std::map<std::string, std::vector<const Json*>> by_clip;
    std::map<std::string, int> worst;
    for (const Json& row : eval["rows"]) {
      if (row["direction"] != direction) continue;
      const std::string clip = row["clip"];
      by_clip[clip].push_back(&row);
      const std::string v = row.value("verdict", std::string("error"));
      worst[clip] = std::max(worst[clip], v == "pass" ? 0 : v == "warn" ? 1 : v == "fail" ? 2 : 3);
    }
    std::vector<std::string> clips;
    for (const auto& [clip, rows] : by_clip) clips.push_back(clip);
    std::stable_sort(clips.begin(), clips.end(), [&](const std::string& a, const std::string& b) { return worst[a] > worst[b]; });
    html += "<details><summary>" + std::to_string(clips.size()) + " clips, worst first</summary>";
    for (const std::string& clip : clips) {
      html += "<h3>" + motion::xml_escape(clip) + "</h3><p>";
      for (const Json* row : by_clip[clip]) {
        const std::string v = row->value("verdict", std::string("error"));
        html += row->value("method", std::string()) + ": <span class=" + v + ">" + v + "</span>";
        if (row->contains("report")) html += " (<a href='" + row->value("report", std::string()) + "'>report</a>)";
        if (row->contains("error")) html += " " + motion::xml_escape(row->value("error", std::string()));
        html += " &nbsp; ";
      }
      html += "</p>";
      const std::string source_strip = "sources/" + clip + ".svg";
      html += "<img src='" + source_strip + "' alt='source'>";
      for (const Json* row : by_clip[clip])
        if (row->contains("strip")) html += "<img src='" + row->value("strip", std::string()) + "' alt='output'>";
      // The bodies: each method's simulated creature with its ghost, the source beside it.
      for (const Json* row : by_clip[clip]) {
        if (!row->contains("sheet")) continue;
        html += "<figure><img src='" + row->value("sheet", std::string()) + "' alt='sheet'><figcaption>" +
                motion::xml_escape(row->value("method", std::string())) + ": the simulated body, its ghost, the source beside (green)</figcaption></figure>";
      }
    }
    html += "</details>";
  }
  return html + "</body></html>\n";
}

}  // namespace puppetry::app
