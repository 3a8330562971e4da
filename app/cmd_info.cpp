// puppetry info FILE…: skeleton, timing, detected unit and up axis, height, roles, contacts.
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/roles.h"

namespace puppetry::app {

namespace {

using nlohmann::json;
using namespace puppetry::motion;

struct InfoOptions {
  std::vector<std::string> inputs;
  FrameOptions frame;
  std::string roles_file;
  bool as_json = false;
};

std::string channel_layout(const Joint& j) {
  std::string s;
  for (Channel c : j.channels) s += std::string(s.empty() ? "" : " ") + channel_name(c);
  return s.empty() ? "none" : s;
}

json describe(const std::string& input, const InfoOptions& o, const RoleOverrides* overrides) {
  const Motion raw = load_input(input);
  NormaliseReport report;
  const Motion m = normalise(raw, o.frame.normalise_options(), &report);
  const Roles roles = detect_roles(m, overrides);
  const ContactLabels contacts = label_contacts(m, roles);
  const Skeleton& skel = m.skeleton;

  json j;
  j["file"] = input;
  std::map<std::string, int> layouts;
  for (const Joint& joint : skel.joints) ++layouts[channel_layout(joint)];
  j["skeleton"] = {{"joints", skel.joint_count()},
                   {"end_sites", skel.end_sites.size()},
                   {"root", skel.joints[0].name},
                   {"root_channels", channel_layout(skel.joints[0])},
                   {"channel_layouts", layouts},
                   {"channels_per_frame", skel.total_channels()}};
  j["frames"] = m.frame_count();
  j["leading_jump_frames"] = leading_jump_frames(m);  // validate drops them (CMU's synthetic T-pose)
  j["fps"] = m.fps();
  j["duration_s"] = m.duration_s();
  j["unit"] = {{"name", unit_name(report.unit)}, {"detected", report.unit_detected}, {"reason", report.unit_reason},
               {"unsure", report.unit_unsure}, {"meters_per_unit", report.scale_factor}};
  j["up_axis"] = {{"name", report.up.name()}, {"detected", report.up_detected}, {"reason", report.up_reason}};
  j["ground_offset_m"] = report.ground_offset_m;
  j["floor"] = {{"mode", report.floor.name()}, {"detected_from_file_zero_m", report.detected_floor_m},
                {"tilt_deg", report.floor_tilt.fitted ? json(report.floor_tilt.angle_rad * 180 / kPi) : json()},
                {"levelled", report.floor_levelled}, {"tilt", floor_tilt_text(report)}};
  if (report.floor_levelled) {  // the turn normalisation made, so the canonical positions can be reproduced
    const Vec3& up = report.floor_tilt.up;
    const Vec3& pivot = report.floor_tilt.pivot;
    j["floor"]["levelled_up"] = {up.x(), up.y(), up.z()};
    j["floor"]["levelled_about_m"] = {pivot.x(), pivot.y(), pivot.z()};
  }
  j["height_m"] = report.height_m;
  j["leg_length_m"] = leg_length(skel, roles);
  j["roles"] = json::array();
  for (const Effector& e : roles.effectors)
    j["roles"].push_back({{"joint", skel.joints[e.joint].name}, {"role", role_name(e.role)}, {"side", side_name(e.side)},
                          {"foot", e.foot}, {"by", e.reason}});
  j["contacts"] = json::array();
  for (size_t i = 0; i < contacts.feet.size(); ++i)
    j["contacts"].push_back({{"foot", skel.joints[contacts.feet[i]].name},
                             {"duty_factor", contacts.duty_factor(static_cast<int>(i))},
                             {"stances", contacts.stance_count(static_cast<int>(i))}});
  return j;
}

void print_text(const json& j) {
  const json& s = j["skeleton"];
  std::printf("%s\n", j["file"].get<std::string>().c_str());
  std::printf("  skeleton   %d joints, %d end sites, root %s (%s), %d channels per frame\n", s["joints"].get<int>(),
              s["end_sites"].get<int>(), s["root"].get<std::string>().c_str(), s["root_channels"].get<std::string>().c_str(),
              s["channels_per_frame"].get<int>());
  for (const auto& [layout, count] : s["channel_layouts"].items())
    std::printf("             %3d × %s\n", count.get<int>(), layout.c_str());
  std::printf("  frames     %d at %.4g fps (%.3f s)\n", j["frames"].get<int>(), j["fps"].get<double>(),
              j["duration_s"].get<double>());
  if (const int lead = j["leading_jump_frames"].get<int>(); lead > 0) {
    std::printf("             the first %d cut off from the take by a jump (a synthetic pose): validate drops them\n", lead);
  }
  std::printf("  unit       %s%s: %s\n", j["unit"]["name"].get<std::string>().c_str(),
              j["unit"]["detected"].get<bool>() ? " (detected)" : "", j["unit"]["reason"].get<std::string>().c_str());
  std::printf("  up axis    %s%s: %s\n", j["up_axis"]["name"].get<std::string>().c_str(),
              j["up_axis"]["detected"].get<bool>() ? " (detected)" : "", j["up_axis"]["reason"].get<std::string>().c_str());
  std::printf("  normalised scaled ×%g to meters, Y-up, moved %+.4f m vertically onto the floor\n",
              j["unit"]["meters_per_unit"].get<double>(), j["ground_offset_m"].get<double>());
  std::printf("  floor tilt %s\n", j["floor"]["tilt"].get<std::string>().c_str());
  std::printf("  height     %.3f m at rest; leg length %.3f m\n", j["height_m"].get<double>(), j["leg_length_m"].get<double>());
  std::printf("  roles\n");
  for (const json& r : j["roles"])
    std::printf("             %-9s %-6s %-28s%s  (%s)\n", r["role"].get<std::string>().c_str(),
                r["side"].get<std::string>().c_str(), r["joint"].get<std::string>().c_str(),
                r["foot"].get<bool>() ? " foot" : "     ", r["by"].get<std::string>().c_str());
  std::printf("  contacts\n");
  if (j["contacts"].empty()) std::printf("             no feet\n");
  for (const json& c : j["contacts"])
    std::printf("             %-28s duty factor %.2f, %d stances\n", c["foot"].get<std::string>().c_str(),
                c["duty_factor"].get<double>(), c["stances"].get<int>());
}

}  // namespace

Runner add_info_command(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Summarise motion files: skeleton, timing, unit, up axis, roles, contacts");
  cmd->add_option("inputs", o->inputs, "BVH files, or " + builtin_help())->required();
  o->frame.add_to(*cmd);
  cmd->add_option("--roles", o->roles_file, "TOML file correcting the detected roles (see README)")->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->as_json, "Print a JSON array, one object per file");
  return [o] {
    std::unique_ptr<RoleOverrides> overrides;
    if (!o->roles_file.empty()) overrides = std::make_unique<RoleOverrides>(RoleOverrides::read(o->roles_file));
    json all = json::array();
    for (const std::string& input : o->inputs) {
      const json j = describe(input, *o, overrides.get());
      if (o->as_json) all.push_back(j);
      else print_text(j);
    }
    if (o->as_json) std::printf("%s\n", all.dump(2).c_str());
    return kExitOk;
  };
}

}  // namespace puppetry::app
