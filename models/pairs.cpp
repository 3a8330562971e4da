#include "models/pairs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "motion/bvh.h"
#include "motion/error.h"
#include "motion/file_io.h"

namespace puppetry::models {

using motion::Error;

void PairOptions::validate() const {
  if (creature_a.empty() || creature_b.empty()) throw Error("pairs: two creatures are needed");
  if (gaits.empty()) throw Error("pairs: no gaits given");
  if (phases.empty()) throw Error("pairs: no phases given");
  for (double fr : froudes) {
    if (!(fr > 0 && fr <= 10)) throw Error("pairs: Froude number " + std::to_string(fr) + " is not in (0, 10]");
  }
  for (double ph : phases) {
    if (!std::isfinite(ph)) throw Error("pairs: phases must be finite");
  }
  if (out_dir.empty()) throw Error("pairs: no output folder given");
}

namespace {

nlohmann::json summary_to_json(const GaitSummary& s) {
  nlohmann::json j;
  j["creature"] = s.creature;
  j["gait"] = s.gait;
  j["gait_class"] = gait_class_name(s.gait_class);
  j["leg_length_m"] = s.leg_length_m;
  j["froude"] = s.froude;
  j["speed_m_s"] = s.speed_m_s;
  j["stride_hz"] = s.stride_hz;
  j["duty_factor"] = s.duty_factor;
  j["step_height_m"] = s.step_height_m;
  j["phase"] = s.phase;
  j["seconds"] = s.seconds;
  j["fps"] = s.fps;
  j["yaw_rate_rad_s"] = s.yaw_rate_rad_s;
  j["touchdown_phases"] = s.touchdown;
  j["unreachable_frames"] = s.unreachable_frames;
  nlohmann::json stances = nlohmann::json::array();
  for (const auto& leg : s.stances_s) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& [on, off] : leg) list.push_back({on, off});
    stances.push_back(list);
  }
  j["stances_s"] = stances;
  return j;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::string summary_json(const GaitSummary& s, int indent) { return summary_to_json(s).dump(indent); }

PairSet write_pairs(const PairOptions& o, const std::function<void(const std::string&)>& progress) {
  o.validate();
  const Creature a = load_creature(o.creature_a), b = load_creature(o.creature_b);
  PairSet set;
  nlohmann::json manifest;
  manifest["version"] = 1;
  manifest["phase_reference"] = "phase 0 is the touchdown of the left hind leg (a biped's left foot)";
  manifest["correspondence"] =
      "same gait class, Froude number, phase at t = 0 and duration; gait phase at time t is phase + stride_hz * t";
  manifest["pairs"] = nlohmann::json::array();
  // Every gait resolves for both creatures before anything is written.
  std::vector<std::pair<const GaitSpec*, const GaitSpec*>> gaits;
  for (const std::string& gait : o.gaits) {
    const GaitSpec& ga = find_gait(a.plan.kind, gait);
    gaits.push_back({&ga, &find_gait(b.plan.kind, gait_class_name(ga.gait_class))});
  }
  std::filesystem::create_directories(o.out_dir);
  for (const auto& [ga_ptr, gb_ptr] : gaits) {
    const GaitSpec &ga = *ga_ptr, &gb = *gb_ptr;
    // Standing gaits have no speed or phase: one pair each.
    const std::vector<double> froudes = o.froudes.empty() || !ga.stepping ? std::vector<double>{ga.froude} : o.froudes;
    const std::vector<double> phases = ga.stepping ? o.phases : std::vector<double>{0};
    for (double froude : froudes) {
      for (double phase : phases) {
        Pair pair;
        pair.gait_class = gait_class_name(ga.gait_class);
        pair.froude = froude;
        pair.phase = phase;
        pair.seconds = o.seconds;
        const std::string stem = ga.stepping ? "_fr" + fixed(froude, 2) + "_ph" + fixed(phase, 2) : "";
        for (int k = 0; k < 2; ++k) {
          const Creature& c = k == 0 ? a : b;
          GaitOptions go;
          go.gait = k == 0 ? ga.name : gb.name;
          if (ga.stepping) go.froude = froude;
          go.phase = phase;
          go.seconds = o.seconds;
          go.fps = o.fps;
          go.seed = o.seed;
          GaitResult g = generate_gait(c, go);
          PairClip& clip = k == 0 ? pair.a : pair.b;
          clip.creature = c.plan.name;
          clip.gait = go.gait;
          clip.file = c.plan.name + "_" + go.gait + stem + ".bvh";
          clip.summary = g.summary;
          motion::write_bvh(g.motion, (std::filesystem::path(o.out_dir) / clip.file).string());
        }
        if (progress) progress(pair.a.file + " + " + pair.b.file);
        nlohmann::json entry;
        entry["gait_class"] = pair.gait_class;
        entry["froude"] = froude;
        entry["phase"] = phase;
        entry["seconds"] = o.seconds;
        for (int k = 0; k < 2; ++k) {
          const PairClip& clip = k == 0 ? pair.a : pair.b;
          nlohmann::json cj = summary_to_json(clip.summary);
          cj.erase("stances_s");
          cj["file"] = clip.file;
          entry[k == 0 ? "a" : "b"] = cj;
        }
        manifest["pairs"].push_back(entry);
        set.pairs.push_back(pair);
      }
    }
  }
  set.manifest_path = (std::filesystem::path(o.out_dir) / "manifest.json").string();
  motion::write_file_atomic(set.manifest_path, manifest.dump(2) + "\n");
  return set;
}

}  // namespace puppetry::models
