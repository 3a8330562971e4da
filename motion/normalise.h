// Normalise: bring any motion to the canonical frame (meters, Y-up, on the floor at rest), and
// say what was detected and done: silent unit and axis guesses are what breaks peer tools.
#pragma once
#include <optional>
#include <string>

#include "motion/floor.h"
#include "motion/motion.h"

namespace puppetry::motion {

enum class LengthUnit { Meter, Centimeter, Millimeter, Inch, Cmu };
const char* unit_name(LengthUnit unit);   // "m", "cm", "mm", "inch", "cmu"
double meters_per_unit(LengthUnit unit);  // CMU's unit is 0.0564 m (hips ≈ 17 units high)
LengthUnit parse_unit(const std::string& text);  // throws Error

// An up direction: a coordinate axis (0 = X, 1 = Y, 2 = Z) and a sign.
struct UpAxis {
  int axis = 1;
  int sign = 1;
  std::string name() const;                 // "+Y", "-Z", …
  static UpAxis parse(const std::string& text);  // "y", "+Z", "-x"; throws Error
};

// Where the floor is: found from the motion (its lowest points at rest), the file's own zero (what
// retargeted outputs and game-engine clips mean), or a height given in the file's length unit.
enum class FloorMode { Detect, File, Height };
struct Floor {
  FloorMode mode = FloorMode::Detect;
  double height = 0;  // FloorMode::Height: along the up axis, in the file's unit
  static Floor parse(const std::string& text);  // "detect", "file" or a number; throws Error
  std::string name() const;                     // as parsed
};

struct NormaliseOptions {
  std::optional<LengthUnit> unit;  // detected when unset
  std::optional<UpAxis> up;        // detected when unset
  bool to_floor = true;            // shift vertically so the floor is at y = 0
  Floor floor;
};

struct NormaliseReport {
  LengthUnit unit = LengthUnit::Meter;
  bool unit_detected = false;
  std::string unit_reason;
  bool unit_unsure = false;     // detected, but no unit gives the body a plausible size
  UpAxis up;
  bool up_detected = false;
  std::string up_reason;
  double scale_factor = 1;      // file units → meters
  double ground_offset_m = 0;   // added to every height after scaling
  Floor floor;
  // Where the detected floor lies from the file's own zero, in meters (whatever the floor mode): a
  // clip that floats or sinks as a whole shows here.
  double detected_floor_m = 0;
  // The floor's tilt found in the file (motion/floor.h), whatever the floor mode; under `detect` it
  // is levelled where why_not_levelled finds nothing against it.
  FloorTilt floor_tilt;
  bool floor_levelled = false;
  double height_m = 0;          // rest-pose height in the canonical frame
};

UpAxis detect_up_axis(const Motion& motion, std::string* reason = nullptr);
// `up` is the file's up axis; the height along it picks the unit.
// `unsure` (may be null) is set when no unit gives the body a plausible size (an upright biped
// outside 1–2.3 m in every unit): the nearest is taken and the reason says so.
LengthUnit detect_unit(const Motion& motion, const UpAxis& up, std::string* reason = nullptr, bool* unsure = nullptr);
Motion normalise(const Motion& motion, const NormaliseOptions& options = {}, NormaliseReport* report = nullptr);
// The floor's tilt in words: "0.90° ± 0.06°, levelled", "5.03° ± 1.60°, not levelled (over 3°: …)", …
std::string floor_tilt_text(const NormaliseReport& report);

// Rest-pose extent along the up axis, in the motion's own unit.
double rest_height(const Skeleton& skeleton, const UpAxis& up = {});

}  // namespace puppetry::motion
