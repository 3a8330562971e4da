// Where the benchmarks find the shared data: $PUPPETRY_DATA, else ../shared/data beside the repository.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <string>

namespace puppetry::bench {

inline std::string data_root() {
  const char* env = std::getenv("PUPPETRY_DATA");
  return env && *env ? env : std::string(PUPPETRY_SOURCE_DIR) + "/../shared/data";
}

// The path of `relative` below the data root, or "" when it is not there.
inline std::string data_file(const std::string& relative) {
  const std::string path = data_root() + "/" + relative;
  return std::filesystem::exists(path) ? path : "";
}

}  // namespace puppetry::bench

#if __has_include("transfer/source.h")
#include "models/creature.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/normalise.h"
#include "transfer/source.h"

namespace puppetry::bench {

// A shared clip prepared as a retarget source, or without the data a 20 s built-in walk of the creature.
inline transfer::Source source_of(const std::string& relative, const std::string& fallback_creature) {
  const std::string path = data_file(relative);
  if (!path.empty()) return transfer::prepare_source(motion::normalise(motion::read_bvh(path)), path);
  models::GaitOptions o;
  o.seconds = 20;
  return transfer::prepare_source(models::generate_gait(models::load_creature(fallback_creature), o).motion, "builtin", "",
                                  fallback_creature);
}

}  // namespace puppetry::bench
#endif
