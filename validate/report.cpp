#include "validate/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "validate/grading.h"
#include "metrics/strip.h"
#include "metrics/svg.h"
#include "motion/error.h"
#include "motion/contacts.h"

namespace puppetry::validate {

namespace {

std::string fmt(double v, const char* pattern = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, pattern, v);
  return buf;
}

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

// A time plot of one or more series with optional bands under it (one row per band series).
std::string time_plot(const std::string& title, double seconds, const std::vector<std::vector<double>>& series,
                      const std::vector<std::string>& names, const std::string& unit,
                      const std::vector<std::vector<uint8_t>>& bands = {}, const std::vector<std::string>& band_names = {},
                      int bands_per_colour = 2) {
  const double w = 900, h = 170, left = 110, top = 24, bar = 8;
  metrics::Svg svg(w + left + 20, top + h + 30 + bands.size() * (bar + 3) + 10);
  svg.text(left, 16, title, 13);
  double hi = 1e-9, lo = 0;
  for (const auto& s : series) {
    for (double v : s) hi = std::max(hi, v), lo = std::min(lo, v);
  }
  svg.rect(left, top, w, h, "#f6f6f6");
  auto x = [&](size_t i, size_t n) { return left + w * (n > 1 ? static_cast<double>(i) / (n - 1) : 0); };
  auto y = [&](double v) { return top + h * (1 - (v - lo) / (hi - lo)); };
  for (size_t k = 0; k < series.size(); ++k) {
    std::vector<std::pair<double, double>> pts;
    const size_t n = series[k].size(), step = std::max<size_t>(1, n / 1500);
    for (size_t i = 0; i < n; i += step) pts.push_back({x(i, n), y(series[k][i])});
    svg.polyline(pts, kColors[k % 8], 1.4);
    if (k < names.size()) svg.text(left + w - 4, top + 14 + 12 * k, names[k], 10, "end", kColors[k % 8]);
  }
  svg.text(left - 4, top + 8, fmt(hi) + " " + unit, 10, "end");
  svg.text(left - 4, top + h, fmt(lo) + " " + unit, 10, "end");
  for (size_t b = 0; b < bands.size(); ++b) {
    const double by = top + h + 6 + b * (bar + 3);
    if (b < band_names.size()) svg.text(left - 4, by + bar - 1, band_names[b], 9, "end", "#444");
    const size_t n = bands[b].size();
    for (size_t i = 0; i < n;) {
      if (!bands[b][i]) {
        ++i;
        continue;
      }
      size_t e = i;
      while (e < n && bands[b][e]) ++e;
      svg.rect(x(i, n), by, std::max(1.0, x(e - 1, n) - x(i, n)), bar, kColors[(b / bands_per_colour) % 8],
                0.9 / (1 + static_cast<double>(b % bands_per_colour)));
      i = e;
    }
  }
  svg.text(left, top + h + 6 + bands.size() * (bar + 3) + 14, "0 s", 10);
  svg.text(left + w, top + h + 6 + bands.size() * (bar + 3) + 14, fmt(seconds, "%.1f") + " s", 10, "end");
  return svg.str();
}

// The feet's relative phases on a stride clock: foot 0 at the top, time running clockwise; small
// dots per fitted window, big dots their mean, rings the nearest canonical gait at its best shift.
std::string phase_clock(const std::string& title, const metrics::GaitPhase& phase, const std::vector<metrics::FootPlace>& places,
                        const std::vector<std::string>& names) {
  const double r = 80, cx = 110, cy = 120;
  metrics::Svg svg(440, 250);
  svg.text(10, 16, title, 13);
  if (!phase.valid) {
    svg.text(10, 40, "no stride fits: the feet do not all step", 11);
    return svg.str();
  }
  svg.ring(cx, cy, r, "#999");
  for (int q = 0; q < 4; ++q) {
    const double ang = q * M_PI / 2;
    svg.line(cx + (r - 5) * std::sin(ang), cy - (r - 5) * std::cos(ang), cx + (r + 5) * std::sin(ang), cy - (r + 5) * std::cos(ang), "#999");
  }
  auto at = [&](double cycles, double radius) {
    return std::pair<double, double>{cx + radius * std::sin(2 * M_PI * cycles), cy - radius * std::cos(2 * M_PI * cycles)};
  };
  for (const metrics::GaitPattern& p : metrics::canonical_patterns(places)) {
    if (p.name != phase.nearest_gait) continue;
    const double shift = metrics::best_shift_cycles(phase.relative_cycles, p.touchdown_cycles);
    for (size_t k = 0; k < p.touchdown_cycles.size(); ++k) {
      const auto [x, y] = at(p.touchdown_cycles[k] + shift, r);
      svg.ring(x, y, 9, kColors[k % 8], 1.5);
    }
  }
  for (const std::vector<double>& w : phase.window_relative_cycles) {
    for (size_t k = 0; k < w.size(); ++k) {
      const auto [x, y] = at(w[k], r - 14);
      svg.circle(x, y, 2, kColors[k % 8]);
    }
  }
  for (size_t k = 0; k < phase.relative_cycles.size(); ++k) {
    const auto [x, y] = at(phase.relative_cycles[k], r);
    svg.circle(x, y, 5, kColors[k % 8]);
    svg.text(230, 40 + 14 * k, (k < names.size() ? names[k] : "foot") + "  " + fmt(phase.relative_cycles[k], "%.2f"), 10, "start",
             kColors[k % 8]);
  }
  svg.text(10, 232, "nearest: " + (phase.nearest_gait.empty() ? std::string("none") : phase.nearest_gait) + " (" +
                        fmt(phase.distance_cycles, "%.2f") + " cycles off) · " + fmt(phase.frequency_hz, "%.2f") + " Hz · " +
                        std::to_string(phase.fitted_windows) + "/" + std::to_string(phase.windows) + " windows",
           10);
  return svg.str();
}

}  // namespace

std::string report_json(const ClipAnalysis& a, const ReportInfo& info) {
  nlohmann::json j;
  j["clip"] = info.clip;
  j["creature"] = info.creature;
  if (!info.source.empty()) j["source"] = info.source;
  if (info.dropped_leading_frames > 0) j["dropped_leading_frames"] = info.dropped_leading_frames;
  j["floor"] = {{"mode", info.floor}, {"detected_from_file_zero_m", info.detected_floor_m},
                {"tilt_deg", info.floor_tilt_deg >= 0 ? nlohmann::json(info.floor_tilt_deg) : nlohmann::json()},
                {"levelled", info.floor_levelled}};
  if (!info.floor_tilt.empty()) j["floor"]["tilt"] = info.floor_tilt;
  if (!info.unit_doubt.empty()) j["unit_doubt"] = info.unit_doubt;
  if (!info.sheet_png.empty()) j["contact_sheet"] = "in report.html";
  if (!info.sheet_missing.empty()) j["contact_sheet_missing"] = info.sheet_missing;
  j["verdict"] = verdict_name(a.verdict);
  j["frames"] = a.frames;
  j["seconds"] = a.frames * a.frame_time_s;
  nlohmann::json metrics = nlohmann::json::object();
  for (const Metric& m : a.metrics) {
    nlohmann::json e;
    e["value"] = m.applicable ? nlohmann::json(m.value) : nlohmann::json(nullptr);
    e["unit"] = m.unit;
    e["verdict"] = m.applicable ? verdict_name(m.verdict) : "n/a";
    e["description"] = m.description;
    if (m.warn > 0) e[m.below ? "warn_below" : "warn_above"] = m.warn;
    if (m.fail > 0) e[m.below ? "fail_below" : "fail_above"] = m.fail;
    e["source_value"] = m.source_value ? nlohmann::json(*m.source_value) : nlohmann::json(nullptr);
    if (m.verdict != Verdict::Pass && m.worst_begin >= 0) {
      e["worst_window_s"] = {m.worst_begin * a.frame_time_s, m.worst_end * a.frame_time_s};
    }
    metrics[m.id] = e;
  }
  j["metrics"] = metrics;
  if (!a.survived_frames.empty()) {
    j["simulation"] = {{"assisted_frames", a.survived_frames[0]}, {"unassisted_frames", a.survived_frames[1]},
                       {"unassisted_failure", a.failure},
                       {"support_shift_m", a.support_shift_m}, {"support_shift_frames", a.support_shift_frames}};
    if (a.fall.fell()) {
      j["simulation"]["unassisted_fall_s"] = a.fall.end * a.frame_time_s;
      j["simulation"]["before_the_fall"] = {{"window_s", {a.fall.begin * a.frame_time_s, a.fall.end * a.frame_time_s}},
                                            {"fewest_feet_down", a.fall.fewest_feet_down},
                                            {"most_residual_force_mg", a.fall.most_residual_force},
                                            {"most_zmp_outside_m", a.fall.most_zmp_outside_m}};
    }
    if (a.search) {
      // No wall-clock time here: the same seed and clip give the same report.
      j["simulation"]["search"] = {{"controller", a.search->controller}, {"plain_frames", a.search->plain_frames}, {"frames", a.search->frames},
                                   {"failure", a.search->failure}, {"trials", a.search->trials},
                                   {"backtracks", a.search->backtracks},
                                   {"median_tracking_error_m", a.search->median_tracking_error_m},
                                   {"p95_root_error_m", a.search->p95_root_error_m}};
    }
  }
  return j.dump(2) + "\n";
}

std::string report_html(const ClipAnalysis& a, const ReportInfo& info, const motion::Motion& motion, const motion::Roles& roles) {
  const double seconds = a.frames * a.frame_time_s;
  std::string h = "<!doctype html><html><head><meta charset=\"utf-8\"><title>Puppetry report: " + metrics::svg_escape(info.clip) +
                  "</title><style>body{font-family:sans-serif;margin:24px;color:#222}table{border-collapse:collapse}"
                  "td,th{padding:4px 10px;border-bottom:1px solid #ddd;text-align:left;font-size:13px}"
                  ".pass{background:#d9f2d9}.warn{background:#fff1c2}.fail{background:#f7c9c9}"
                  ".badge{display:inline-block;padding:4px 12px;border-radius:4px;font-weight:bold}img{max-width:100%}</style></head><body>\n";
  h += "<h1>" + metrics::svg_escape(info.clip) + "</h1>\n<p>creature: " + metrics::svg_escape(info.creature) +
       (info.source.empty() ? "" : " · source: " + metrics::svg_escape(info.source)) + " · " + fmt(seconds, "%.1f") + " s, " +
       std::to_string(a.frames) + " frames" +
       (info.dropped_leading_frames > 0 ? " (the file's first " + std::to_string(info.dropped_leading_frames) +
                                              (info.dropped_leading_frames == 1 ? " frame" : " frames") +
                                              " dropped: a jump cuts them off from the take)"
                                        : "") +
       "</p>\n<p>floor: " + metrics::svg_escape(info.floor) + " · the detected floor lies " + fmt(100 * info.detected_floor_m, "%+.1f") +
       " cm from the file's own zero" + (info.floor_tilt.empty() ? "" : " · its tilt: " + metrics::svg_escape(info.floor_tilt)) +
       (info.unit_doubt.empty() ? "" : " · <b>unit: " + metrics::svg_escape(info.unit_doubt) + "</b>") +
       "</p>\n";
  h += "<p>verdict: <span class=\"badge " + std::string(verdict_name(a.verdict)) + "\">" + verdict_name(a.verdict) + "</span>";
  if (a.survived_frames.size() == 2) {
    h += std::string(a.search ? " · unassisted rollout, corrected: " : " · unassisted rollout: ") + std::to_string(a.survived_frames[1]) + "/" +
         std::to_string(a.frames) + " frames";
    if (a.search) {
      h += " (plain tracking fell at " + fmt(a.search->plain_frames * a.frame_time_s, "%.2f") + " s; " + a.search->controller + " ran " +
           std::to_string(a.search->trials) + (a.search->controller == "window search" ? " trial windows" : " rollouts") + ", backed up " +
           std::to_string(a.search->backtracks) +
           " times; its median tracking error " + fmt_cm(a.search->median_tracking_error_m) + ", root within " +
           fmt_cm(a.search->p95_root_error_m) + " of the motion 95 % of the time)";
    }
    if (a.fall.fell()) {
      h += " (" + metrics::svg_escape(a.failure) + " at " + fmt(a.fall.end * a.frame_time_s, "%.2f") + " s; in the half second before, the clip stands on as few as " +
           std::to_string(a.fall.fewest_feet_down) + " of " + std::to_string(a.feet) + " feet, needs up to " +
           fmt(a.fall.most_residual_force, "%.2f") + " m·g of outside force and puts its zero-moment point up to " +
           fmt_cm(a.fall.most_zmp_outside_m) + " off its support)";
    }
    if (a.support_shift_frames > 0) {
      h += " · the rollouts track the clip moved up to " + fmt_cm(a.support_shift_m) + " over its feet on " +
           std::to_string(a.support_shift_frames) + " frames, where the body's zero-moment point left them";
    }
  }
  h += "</p>\n<table><tr><th>metric</th><th>value</th><th>unit</th><th>warn</th><th>fail</th><th>source</th>"
       "<th>verdict</th><th>worst window</th><th>what it measures</th></tr>\n";
  for (const Metric& m : a.metrics) {
    const std::string bound = m.below ? "&lt; " : "&gt; ";
    const std::string verdict = m.applicable ? verdict_name(m.verdict) : "n/a";
    h += "<tr class=\"" + verdict + "\"><td>" + m.id + "</td><td>" + (m.applicable ? fmt(m.value) : "n/a") + "</td><td>" +
         metrics::svg_escape(m.unit) + "</td><td>" + (m.warn > 0 ? bound + fmt(m.warn) : "") + "</td><td>" +
         (m.fail > 0 ? bound + fmt(m.fail) : "") + "</td><td>" + (m.source_value ? fmt(*m.source_value) : "") + "</td><td>" +
         verdict + "</td><td>" +
         (m.verdict != Verdict::Pass && m.worst_begin >= 0
              ? fmt(m.worst_begin * a.frame_time_s, "%.2f") + "–" + fmt(m.worst_end * a.frame_time_s, "%.2f") + " s"
              : "") +
         "</td><td>" + metrics::svg_escape(m.description) + "</td></tr>\n";
  }
  h += "</table>\n";
  if (!info.sheet_png.empty()) {
    h += "<h2>The body</h2>\n<p>" + metrics::svg_escape(info.sheet_caption) + "</p>\n<img alt=\"contact sheet\" src=\"" +
         metrics::png_data_uri(info.sheet_png) + "\">\n";
  } else if (!info.sheet_missing.empty()) {
    h += "<h2>The body</h2>\n<p>No contact sheet: " + metrics::svg_escape(info.sheet_missing) + "</p>\n";
  }
  // Foot heights with contact bands per foot: the labels, the kinematic replay's touches and the
  // assisted rollout's loaded soles. Together they are the gait diagram.
  const bool rolled = !a.rollout_contact.empty();
  std::vector<std::vector<double>> heights(a.feet);
  std::vector<std::vector<uint8_t>> bands;
  std::vector<std::string> band_names;
  for (int k = 0; k < a.feet; ++k) {
    std::vector<uint8_t> kin(a.frames), touch(a.frames), rollout(a.frames);
    for (int f = 0; f < a.frames; ++f) {
      const size_t i = static_cast<size_t>(f) * a.feet + k;
      heights[k].push_back(a.sole_height_m[i]);
      kin[f] = a.contact[i];
      touch[f] = a.sim_contact[i];
      if (rolled) rollout[f] = a.rollout_contact[i];
    }
    bands.push_back(kin);
    bands.push_back(touch);
    band_names.push_back(a.foot_names[k] + " labels");
    band_names.push_back("replay");
    if (rolled) {
      bands.push_back(rollout);
      band_names.push_back("simulated");
    }
  }
  h += "<h2>Feet</h2>\n" +
       time_plot(std::string("sole height above the floor; contact bands: labels (dark), kinematic replay") +
                     (rolled ? ", assisted simulation (lightest)" : " (light)"),
                 seconds, heights, a.foot_names, "m", bands, band_names, rolled ? 3 : 2);
  h += "<h2>Dynamics</h2>\n" + time_plot("residual root force the contacts cannot provide", seconds, {a.residual_force},
                                        {"residual force"}, "m·g");
  if (!a.tracking_error_m.empty()) {
    h += time_plot("tracking error under physics with the root assist", seconds, {a.tracking_error_m}, {"mean body error"}, "m");
  }
  // Without help, over the whole clip when the creature stayed up (a fall is told in words above).
  if (a.survived_frames.size() == 2 && a.survived_frames[1] >= a.frames - 1 && !a.alone_tracking_error_m.empty()) {
    h += time_plot(a.search ? "tracking error without help, corrected rollout" : "tracking error without help", seconds,
                   {a.alone_tracking_error_m, a.alone_root_error_m}, {"mean body error", "root error"}, "m");
  }
  h += "<h2>Gait phase</h2>\n<p>Mid-stance of each foot on a stride clock (cycles after the first foot's, clockwise), "
       "from sinusoid fits to the contact labels.</p>\n" +
       phase_clock("this clip", a.phase, a.foot_places, a.foot_names);
  if (a.source_phase) h += phase_clock("source", *a.source_phase, {}, a.source_foot_names);
  const motion::ContactLabels labels = motion::label_contacts(motion, roles);
  metrics::StripOptions so;
  so.title = info.clip;
  h += "<h2>Poses</h2>\n" + metrics::stick_strip_svg(motion, roles, &labels, so);
  h += "</body></html>\n";
  return h;
}

std::string index_html(const std::string& title, const std::vector<IndexRow>& rows) {
  int count[4] = {0, 0, 0, 0};  // pass, warn, fail, error
  std::string table =
      "<table><tr><th>clip</th><th>verdict</th><th>seconds</th><th>fails</th><th>warns</th><th>residual force (m·g)</th>"
      "<th>ZMP outside</th><th>foot slip (m/s)</th><th>unassisted</th><th>gait</th></tr>\n";
  auto value = [](const ClipAnalysis& a, const char* id, const char* pattern) {
    const Metric* m = a.find(id);
    return m && m->applicable ? fmt(m->value, pattern) : std::string();
  };
  for (const IndexRow& r : rows) {
    if (!r.analysis) {
      ++count[3];
      table += "<tr class=\"fail\"><td>" + metrics::svg_escape(r.name) + "</td><td>error</td><td colspan=\"8\">" + metrics::svg_escape(r.error) +
               "</td></tr>\n";
      continue;
    }
    const ClipAnalysis& a = *r.analysis;
    ++count[static_cast<int>(a.verdict)];
    std::string fails, warns;
    for (const Metric& m : a.metrics) {
      if (!m.applicable || m.verdict == Verdict::Pass) continue;
      std::string& list = m.verdict == Verdict::Fail ? fails : warns;
      list += (list.empty() ? "" : ", ") + m.id;
    }
    const std::string verdict = verdict_name(a.verdict);
    table += "<tr class=\"" + verdict + "\"><td><a href=\"" + metrics::svg_escape(r.link) + "\">" + metrics::svg_escape(r.name) + "</a></td><td>" + verdict +
             "</td><td>" + fmt(a.frames * a.frame_time_s, "%.1f") + "</td><td>" + fails + "</td><td>" + warns + "</td><td>" +
             value(a, "residual_force", "%.2f") + "</td><td>" + value(a, "cop_support", "%.2f") + "</td><td>" +
             value(a, "foot_slip", "%.3f") + "</td><td>" +
             (a.survived_frames.size() == 2 ? fmt(100.0 * a.survived_frames[1] / std::max(1, a.frames), "%.0f") + " %" : "") +
             "</td><td>" + metrics::svg_escape(a.phase.nearest_gait) + "</td></tr>\n";
  }
  table += "</table>\n";
  return "<!doctype html><html><head><meta charset=\"utf-8\"><title>Puppetry batch: " + metrics::svg_escape(title) +
         "</title><style>body{font-family:sans-serif;margin:24px}table{border-collapse:collapse}"
         "td,th{padding:4px 10px;border-bottom:1px solid #ddd;text-align:left;font-size:13px}"
         ".pass{background:#d9f2d9}.warn{background:#fff1c2}.fail{background:#f7c9c9}</style></head><body>\n<h1>" +
         metrics::svg_escape(title) + "</h1>\n<p>" + std::to_string(rows.size()) + " clips: " + std::to_string(count[0]) + " pass, " +
         std::to_string(count[1]) + " warn, " + std::to_string(count[2]) + " fail" +
         (count[3] ? ", " + std::to_string(count[3]) + " could not be read" : std::string()) +
         ". ZMP outside: share of stance frames whose zero-moment point is off the support polygon; unassisted: how much "
         "of the clip the creature tracks without help.</p>\n" + table + "</body></html>\n";
}

namespace {
constexpr char kOffsetsMagic[] = "PUPPETRY-OFFSETS 1\n";
}

std::string search_offsets_file(const SearchOutcome& search) {
  const size_t frames = search.nu > 0 ? search.target_offset_rad.size() / search.nu : 0;
  std::string out = kOffsetsMagic + std::to_string(frames) + " " + std::to_string(search.nu) + "\n";
  static_assert(sizeof(double) == 8, "IEEE doubles");
  out.append(reinterpret_cast<const char*>(search.target_offset_rad.data()), search.target_offset_rad.size() * sizeof(double));
  return out;
}

SearchOutcome read_search_offsets(const std::string& path, int* frames) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw motion::Error(path + ": cannot read");
  std::string magic(sizeof kOffsetsMagic - 1, '\0');
  in.read(magic.data(), static_cast<std::streamsize>(magic.size()));
  if (magic != kOffsetsMagic) throw motion::Error(path + ": not a Puppetry search_offsets.bin (its first line)");
  long f = -1, nu = -1;
  in >> f >> nu;
  if (!in || in.get() != '\n' || f < 1 || nu < 1 || f > 10000000 || nu > 100000) {
    throw motion::Error(path + ": line 2 is not the frames and actuators");
  }
  SearchOutcome s;
  s.nu = static_cast<int>(nu);
  s.target_offset_rad.resize(static_cast<size_t>(f) * nu);
  in.read(reinterpret_cast<char*>(s.target_offset_rad.data()), static_cast<std::streamsize>(s.target_offset_rad.size() * sizeof(double)));
  if (in.gcount() != static_cast<std::streamsize>(s.target_offset_rad.size() * sizeof(double))) {
    throw motion::Error(path + ": cut short (" + std::to_string(f) + " frames × " + std::to_string(nu) + " actuators expected)");
  }
  for (size_t i = 0; i < s.target_offset_rad.size(); ++i) {
    if (!std::isfinite(s.target_offset_rad[i])) throw motion::Error(path + ": frame " + std::to_string(i / nu) + " holds a non-finite offset");
  }
  *frames = static_cast<int>(f);
  return s;
}

}  // namespace puppetry::validate
