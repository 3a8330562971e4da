#include "transfer/retarget.h"

#include <algorithm>
#include <map>

#include <cmath>
#include <cstdio>

#include "motion/error.h"
#include "transfer/gait_transfer.h"

namespace puppetry::transfer {

namespace {

// Methods a binary adds (puppetry-ae, which links the networks, adds the neural ones).
std::map<std::string, MethodFunction>& registered() {
  static std::map<std::string, MethodFunction> methods;
  return methods;
}

}  // namespace

std::vector<std::string> method_names() {
  std::vector<std::string> names = {"kinematic", "gait"};
  for (const auto& [name, f] : registered()) names.push_back(name);
  return names;
}

const std::vector<std::string>& neural_method_names() {
  static const std::vector<std::string> names = {"lst", "sls", "sls-dummy", "fnn", "lst-unaligned", "lst-nocontext", "lst-latent", "lst-nophase"};
  return names;
}

void register_method(const std::string& name, MethodFunction method) { registered()[name] = std::move(method); }

void RetargetOptions::validate() const {
  auto fail = [](const std::string& field, const std::string& why) { throw motion::Error("retarget option " + field + ": " + why); };
  const std::vector<std::string> names = method_names();
  if (std::find(names.begin(), names.end(), method) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    fail("--method", "'" + method + "' is not a method (" + list + ")");
  }
  if (neural_root != "source" && neural_root != "network") fail("--root", "must be source or network");
  if (contacts != "source" && contacts != "own") fail("--contacts", "must be source or own");
  if (!(fps == 0 || (fps >= 1 && fps <= 1000))) fail("--fps", "must be in [1, 1000] (0: the source's)");
  if (!(stride_warp >= 0.25 && stride_warp <= 4)) fail("--stride-warp", "must be in [0.25, 4]");
  if (!(ik_iterations >= 1 && ik_iterations <= 100)) fail("--ik-iterations", "must be in [1, 100]");
  if (threads < 0) fail("--threads", "must be 0 (every core) or more");
}

RetargetResult retarget(const motion::Motion& source, const Body& sb, const Body& tb, const Correspondence& c,
                        const RetargetOptions& o) {
  o.validate();
  if (sb.roles.feet().empty()) throw motion::Error(sb.name + ": no feet found in the source; give --roles");
  if (tb.roles.feet().empty()) throw motion::Error(tb.name + ": the target has no feet");
  if (source.duration_s() < kMinSourceSeconds) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%d frames (%.2f s); at least %.1f s are needed", source.frame_count(), source.duration_s(),
                  kMinSourceSeconds);
    throw motion::Error(sb.name + ": the source is too short for a stride: " + buf);
  }
  if (!(sb.leg_length_m > 0)) throw motion::Error(sb.name + ": no feet found with a leg above them (leg length 0); give --roles");
  if (!(tb.leg_length_m > 0)) throw motion::Error(tb.name + ": the target's feet have no leg above them (leg length 0)");
  if (o.method == "gait") return retarget_gait(source, sb, tb, o);
  if (o.method == "kinematic") return retarget_kinematic(source, sb, tb, c, o);
  return registered().at(o.method)(source, sb, tb, c, o);
}

}  // namespace puppetry::transfer
