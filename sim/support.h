// The support polygon: the convex hull of the floor points a creature stands on, and how far a
// point (the zero-moment point) lies outside it.
#pragma once
#include <array>
#include <vector>

namespace puppetry::sim {

using FloorPoint = std::array<double, 2>;  // on the floor plane, meters

// Counter-clockwise convex hull (Andrew's monotone chain); collinear points dropped.
std::vector<FloorPoint> convex_hull(std::vector<FloorPoint> points);

// Distance from `p` to the hull of `points` (a point, a segment or a polygon); 0 inside.
double distance_outside_hull_m(const std::vector<FloorPoint>& points, const FloorPoint& p);

}  // namespace puppetry::sim
