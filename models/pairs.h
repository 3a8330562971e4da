// Matched clips of two creatures (same gait class, Froude number, phase and duration) and the
// manifest that lists them: the corresponding pairs cross-domain training reads.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "models/gait.h"

namespace puppetry::models {

struct PairOptions {
  std::string creature_a = "human", creature_b = "dog";
  std::vector<std::string> gaits = {"walk", "trot"};  // names or classes, resolved per creature
  std::vector<double> froudes;                         // empty: each gait's default for creature a
  std::vector<double> phases = {0};
  double seconds = 8, fps = 60;
  uint64_t seed = 1;
  std::string out_dir;
  void validate() const;  // throws motion::Error
};

struct PairClip {
  std::string creature, gait, file;  // file: relative to the manifest
  GaitSummary summary;
};

struct Pair {
  std::string gait_class;
  double froude = 0, phase = 0, seconds = 0;
  PairClip a, b;
};

struct PairSet {
  std::vector<Pair> pairs;
  std::string manifest_path;
};

// Generates every gait × Froude × phase combination for both creatures, writes the BVH files and
// manifest.json into `out_dir` (each file whole or not at all), and reports progress to `progress`
// (may be empty). Throws motion::Error for bad options.
PairSet write_pairs(const PairOptions& options, const std::function<void(const std::string&)>& progress = {});

// The JSON of one gait summary, shared by the manifest and `puppetry gait --json`.
std::string summary_json(const GaitSummary& summary, int indent = -1);

}  // namespace puppetry::models
