#include "validate/subject.h"

#include <cmath>

#include "motion/contacts.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "transfer/body.h"
#include "transfer/source.h"

namespace puppetry::validate {

Subject subject_of(motion::Motion m, const std::string& creature, const std::string& name, bool as_source) {
  Subject s;
  s.dropped_frames = motion::leading_jump_frames(m);
  if (s.dropped_frames > 0) m = motion::crop(m, s.dropped_frames, m.frame_count());
  if (!creature.empty()) {
    const models::Creature c = models::load_creature(creature);
    s.spec = models::body_spec(c);
    s.roles = c.roles();
    s.creature = c.plan.name;
    s.leg_m = c.leg_length_m;
    s.motion = std::move(m);
    return s;
  }
  s.roles = motion::detect_roles(m);
  if (s.roles.feet().empty()) throw motion::Error(name + ": no feet found; give --creature or a roles file");
  // The standing rest, facing +Z: foot places read front and back from it.
  m = transfer::on_standing_skeleton(m, s.roles);
  const transfer::Body body = transfer::body_of_standing(m, s.roles, name);
  if (as_source) m = transfer::add_root_motion(m, s.roles, body.leg_length_m);
  s.spec = models::body_spec(body.skeleton, s.roles);
  // The rest pose (most feet down) may hold a foot tilted, striking or pushing off: soles lie flat where the clip stands.
  s.spec.sole_up = models::stance_sole_up(s.spec, m, motion::label_contacts(m, s.roles));
  s.spec.name = body.name;
  s.creature = "derived from the clip (" + std::to_string(s.roles.feet().size()) + " feet, " +
               std::to_string(static_cast<int>(std::lround(s.spec.mass_kg))) + " kg at 1000 kg/m³)";
  s.leg_m = body.leg_length_m;
  s.motion = std::move(m);
  return s;
}

}  // namespace puppetry::validate
