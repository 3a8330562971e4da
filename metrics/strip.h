// A stick-figure strip: a few frames side by side (side view, following the body), then the
// height of every foot over time with its contact intervals. For eyeballing clips and for reports.
#pragma once
#include <string>

#include "motion/contacts.h"
#include "motion/motion.h"
#include "motion/roles.h"

namespace puppetry::metrics {

struct StripOptions {
  int panels = 6;             // frames shown, evenly spaced
  double panel_px = 170;      // width and height of each frame's panel
  double plot_height_px = 170;
  std::string title;
};

// `motion` in the canonical frame (meters, Y-up). `contacts` may be null (then none are drawn).
std::string stick_strip_svg(const motion::Motion& motion, const motion::Roles& roles, const motion::ContactLabels* contacts,
                            const StripOptions& options = {});

}  // namespace puppetry::metrics
