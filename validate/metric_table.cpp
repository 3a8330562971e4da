#include "validate/metric_table.h"

#include <cstdio>
#include <stdexcept>

namespace puppetry::validate {

// Thresholds: warn where clean procedural gaits stay below, fail above the worst of the real mocap
// in ../shared/data (MANN dog, CMU human), as measured when they were set.
const std::vector<MetricSpec>& metric_table() {
  static const std::vector<MetricSpec> table = {
      {"penetration", "kinematic", "m", "95th percentile over frames of the deepest sole or joint below the floor", Grading::Above, 0.03, 0.2, Scale::None},
      {"float", "kinematic", "m", "highest the body's lowest point (soles included) stays above the floor through a whole second", Grading::Above, 0.03, 0.08, Scale::None},
      {"foot_slip", "kinematic", "m/s", "median horizontal speed of each foot's stillest point within 2 cm (0.1·leg if less) of the floor", Grading::Above, 0.05, 0.35, Scale::FroudeSpeed},
      {"skate_ratio", "kinematic", "", "fraction of those frames in which it slides faster than 0.1·√(g·leg)", Grading::Above, 0.15, 0.85, Scale::None},
      {"jitter", "kinematic", "g·√(g/leg)", "median over frames of the mean joint jerk (differences over about 1/60 s)", Grading::Above, 60, 120, Scale::None},
      {"joint_limits", "kinematic", "", "fraction of frames with a hinge over 2° beyond its range", Grading::Above, 0.01, 0.1, Scale::None},
      {"residual_force", "dynamic", "m·g", "90th percentile of the root force the contacts cannot provide", Grading::Above, 0.35, 1.5, Scale::None},
      {"residual_moment", "dynamic", "m·g·leg", "90th percentile of the root moment the contacts cannot provide", Grading::Above, 0.35, 1.0, Scale::None},
      {"friction_demand", "dynamic", "", "95th percentile of the tangential/normal force ratio the feet need (μ = 0.9)", Grading::Above, 0.7, 0, Scale::None},
      {"torque_demand", "dynamic", "m·g·leg", "95th percentile of the largest joint torque", Grading::Above, 1.0, 2.5, Scale::None},
      {"cop_support", "dynamic", "", "fraction of stance frames whose zero-moment point is more than 0.2·leg outside the planted soles' polygon", Grading::Above, 0.25, 0.8, Scale::None},
      {"flight_consistency", "dynamic", "m/s²", "median ‖c̈ − g‖ of the centre of mass while every foot moves clear of its stance height", Grading::Above, 2.0, 7.0, Scale::None},
      {"survival", "simulation", "", "fraction of the clip the creature tracks without help before it falls (warns when it falls, never fails)", Grading::Info, 0, 0, Scale::None},
      {"tracking_error", "simulation", "m", "median distance of the bodies from the motion, assisted", Grading::Above, 0.1, 0, Scale::Leg},
      {"assist_effort", "simulation", "m·g", "median force of the assist harness needed to follow the motion", Grading::Above, 0.6, 0, Scale::None},
      {"contact_f1", "simulation", "", "F1 of the assisted rollout's sole contacts against the labels", Grading::Below, 0.8, 0, Scale::None},
      {"stride_frequency", "gait", "Hz", "mean stride frequency of the stepping feet", Grading::Info, 0, 0, Scale::None},
      {"duty_factor", "gait", "", "mean fraction of the time each foot is down", Grading::Info, 0, 0, Scale::None},
      {"froude", "gait", "", "v²/(g·leg) from the root's mean speed along its path, leg the hip height", Grading::Info, 0, 0, Scale::None},
      {"cadence", "gait", "", "stride frequency over the one dynamic similarity predicts at the clip's speed and leg (stride ≈ 2.3·Fr^0.3·leg): a clip played too fast steps too often", Grading::Above, 1.4, 2.0, Scale::None},
      {"relative_phase", "gait", "cycles", "RMS distance of the feet's relative phases to the nearest canonical gait", Grading::Above, 0.1, 0, Scale::None},
      {"stride_frequency_ratio", "comparison", "", "target/source stride frequency over the Froude prediction √(Ls/Lt)", Grading::Band, 1.4, 2.0, Scale::None},
      {"speed_ratio", "comparison", "", "target/source Froude number", Grading::Band, 1.4, 2.0, Scale::None},
      {"contact_correlation", "comparison", "", "best mean correlation of matching feet's contacts (same side, same place from the back) over a lag, on stride-normalised time", Grading::Below, 0.6, 0.3, Scale::None},
  };
  return table;
}

const char* scale_name(Scale scale) { return scale == Scale::Leg ? "leg" : scale == Scale::FroudeSpeed ? "√(g·leg)" : ""; }

const MetricSpec& metric_spec(const std::string& id) {
  for (const MetricSpec& s : metric_table()) {
    if (id == s.id) return s;
  }
  throw std::out_of_range("no metric '" + id + "' in the table");
}

std::string metric_table_markdown() {
  std::string out = "| metric | group | unit | warn | fail | what it measures |\n|---|---|---|---|---|---|\n";
  auto bound = [](const MetricSpec& s, double v) -> std::string {
    if (s.grading == Grading::Info || v == 0) return "—";
    char buf[64];
    const char* sign = s.grading == Grading::Above ? "> " : s.grading == Grading::Below ? "< " : "off by ×";
    std::snprintf(buf, sizeof buf, "%s%g%s%s", sign, v, s.scale == Scale::None ? "" : " ", scale_name(s.scale));
    return buf;
  };
  for (const MetricSpec& s : metric_table()) {
    out += std::string("| `") + s.id + "` | " + s.group + " | " + (*s.unit ? s.unit : "—") + " | " + bound(s, s.warn) + " | " +
           bound(s, s.fail) + " | " + s.description + " |\n";
  }
  return out;
}

}  // namespace puppetry::validate
