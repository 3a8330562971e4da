// The floor's tilt in a clip. Capture floors are levelled by hand when the system is calibrated:
// CMU's walkway stands about 1° off level in several sessions, so a walk's last steps are 6 cm
// above its first, and every floor-relative metric (float, slip, support) reads that as a defect.
#pragma once
#include <string>

#include "motion/motion.h"

namespace puppetry::motion {

struct FloorTilt {
  bool fitted = false;         // the feet stood far enough apart to tell (not a clip in place)
  Vec3 up = Vec3::UnitY();     // the floor's normal, fitted from where the feet stand still
  double angle_rad = 0;        // between `up` and +Y
  double uncertainty_rad = 0;  // the angle's standard error
  double rise_m = 0;           // how much higher the tilt puts the highest foothold than the lowest
  double scatter_m = 0;        // the stances' RMS height off the fitted floor
  Vec3 pivot = Vec3::Zero();   // the middle of the footholds: levelling turns about it
  int footholds = 0;           // frames a foot stood still, over all feet
  int stances = 0;             // runs of such frames: each is one sample of the floor
};

constexpr int kMinStances = 6;  // stances, over all feet, a fit needs
// Levelled only where the tilt is this many standard errors: a clip in a small space cannot tell.
constexpr double kLevelledSignificance = 3;
// A tilt that raises the footholds less than this is left: the floor metrics' bands are 2–3 cm.
constexpr double kMinLevelledRise_m = 0.01;
// Nor where the rise is within a few times the stances' own scatter: a dog walking about a small room
// stands its paws 4-10 cm up as its posture changes, and a tilt fitted to that is posture, not floor.
constexpr double kMinLevelledRiseOverScatter = 3;
// A tilt more than this is not a calibration error but a slope, or a fit gone wrong: not levelled.
constexpr double kMaxLevelledTilt_rad = 3.0 * 3.14159265358979323846 / 180;

// `motion` canonical (meters, Y-up). A plane through each foot's stances (where it stands still; each foot
// its own height: ankles stand at different heights above their soles), sloped only along the
// directions the footholds spread over two legs or more: two feet side by side cannot tell a
// sideways tilt. Leading jump frames (CMU's T-pose) are left out.
FloorTilt fit_floor_tilt(const Motion& motion);

// Why a fitted tilt is not one to level ("" when it is): not fitted, steeper than a calibration
// error, not significant, or raising the footholds too little against their 1 cm and their scatter.
std::string why_not_levelled(const FloorTilt& tilt);

// `motion` turned about `tilt.pivot` so that `tilt.up` becomes +Y.
Motion level_floor(const Motion& motion, const FloorTilt& tilt);

}  // namespace puppetry::motion
