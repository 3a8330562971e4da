#include "transfer/correspondence.h"

#include <toml++/toml.h>

#include "metrics/phase.h"
#include "motion/error.h"

namespace puppetry::transfer {

namespace {

std::vector<metrics::FootPlace> places_at_rest(const Body& body) {
  return metrics::foot_places(motion::rest_motion(body.skeleton, 1, 1.0 / 30), body.roles, body.roles.feet());
}

}  // namespace

const EffectorPair* Correspondence::find_target(int target_joint) const {
  for (const EffectorPair& p : pairs) {
    if (p.target == target_joint) return &p;
  }
  return nullptr;
}

PairMap PairMap::read(const std::string& path) {
  PairMap map;
  map.origin = path;
  toml::table table;
  try {
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw motion::Error(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  for (const auto& [key, value] : table) {
    if (key.str() != "pairs") throw motion::Error(path + ": unknown table or key '" + std::string(key.str()) + "' (expected [pairs])");
  }
  const toml::table* pairs = table["pairs"].as_table();
  if (!pairs) throw motion::Error(path + ": no [pairs] table");
  for (const auto& [key, value] : *pairs) {
    const std::optional<std::string> target = value.value<std::string>();
    if (!target) throw motion::Error(path + ":" + std::to_string(value.source().begin.line) + ": pairs." + std::string(key.str()) +
                                     " must be a target joint name in quotes");
    map.pairs.emplace_back(std::string(key.str()), *target);
  }
  return map;
}

Correspondence correspond(const Body& source, const Body& target, const PairMap* map) {
  Correspondence c;
  const std::vector<int> sfeet = source.roles.feet(), tfeet = target.roles.feet();
  const std::vector<metrics::FootPlace> sp = places_at_rest(source), tp = places_at_rest(target);
  for (const motion::Effector& e : target.roles.effectors) {
    EffectorPair p;
    p.target = e.joint;
    p.foot = e.foot;
    if (e.foot) {
      const size_t k = std::find(tfeet.begin(), tfeet.end(), e.joint) - tfeet.begin();
      for (size_t s = 0; s < sfeet.size(); ++s) {
        if (sp[s].side == tp[k].side && sp[s].rank_from_back == tp[k].rank_from_back) {
          p.source = sfeet[s], p.reason = "side and rank from the back";
          break;
        }
      }
    } else {
      for (const motion::Effector& s : source.roles.effectors) {
        if (s.role == e.role && s.side == e.side && e.role != motion::Role::Other) {
          p.source = s.joint, p.reason = "role and side";
          break;
        }
      }
    }
    if (p.source < 0) p.reason = e.foot ? "stepped" : "none";
    c.pairs.push_back(p);
  }
  if (!map) return c;
  std::vector<bool> mapped(c.pairs.size(), false);
  for (const auto& [sname, tname] : map->pairs) {
    const int s = source.skeleton.find(sname), t = target.skeleton.find(tname);
    if (s < 0) throw motion::Error(map->origin + ": pairs." + sname + ": the source has no joint '" + sname + "'");
    if (t < 0) throw motion::Error(map->origin + ": pairs." + sname + ": the target has no joint '" + tname + "'");
    size_t k = 0;
    while (k < c.pairs.size() && c.pairs[k].target != t) ++k;
    if (k == c.pairs.size()) {
      std::string list;
      for (const motion::Effector& e : target.roles.effectors) list += " " + target.skeleton.joints[e.joint].name;
      throw motion::Error(map->origin + ": pairs." + sname + ": target joint '" + tname +
                          "' is not one of the target's end effectors (" + list.substr(list.empty() ? 0 : 1) + ")");
    }
    if (mapped[k]) throw motion::Error(map->origin + ": pairs." + sname + ": target joint '" + tname + "' is paired twice");
    mapped[k] = true;
    c.pairs[k].source = s;
    c.pairs[k].reason = "map";
  }
  return c;
}

std::string describe(const Correspondence& c, const Body& source, const Body& target) {
  std::string out;
  for (const EffectorPair& p : c.pairs) {
    out += "  " + target.skeleton.joints[p.target].name + (p.foot ? " (foot)" : "") + " <- " +
           (p.source >= 0 ? source.skeleton.joints[p.source].name : std::string("-")) + "  (" + p.reason + ")\n";
  }
  return out;
}

}  // namespace puppetry::transfer
