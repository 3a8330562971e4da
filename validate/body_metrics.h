// Metrics of the body against the floor and its own limits: joint ranges, balance (the
// zero-moment point against the support polygon) and ballistic flight.
#pragma once
#include "validate/plausibility.h"
#include "motion/fk.h"
#include "sim/dynamics.h"
#include "sim/replay.h"

namespace puppetry::validate {

// `joint_limits`: the share of frames with a hinge over 2° beyond the plan's range.
Metric joint_limits_metric(const sim::ReplayTrace& replay, const motion::Skeleton& skeleton, int half_window);
// `cop_support`: the share of stance frames whose zero-moment point is more than 0.2·leg outside
// the polygon of the soles near the floor.
Metric cop_support_metric(const sim::InverseDynamicsTrace& id, const sim::ReplayTrace& replay, double leg_m, int half_window);
// `float`: the highest the body's lowest point (soles included) stays above the floor through a
// whole second.
Metric float_metric(const motion::Motion& motion, const motion::Poses& poses, const models::BodySpec& spec,
                    const sim::ReplayTrace& replay, int half_window);
// `flight_consistency`: the median ‖c̈ − g‖ while every foot is off the floor and moving.
Metric flight_metric(const motion::Motion& motion, const motion::Poses& poses, const models::BodySpec& spec,
                     const sim::ReplayTrace& replay, const sim::InverseDynamicsTrace& id, double leg_m, int half_window);

}  // namespace puppetry::validate
