#include "sim/support.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace puppetry::sim {

namespace {

double cross(const FloorPoint& o, const FloorPoint& a, const FloorPoint& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

double distance_to_segment(const FloorPoint& a, const FloorPoint& b, const FloorPoint& p) {
  const double ex = b[0] - a[0], ey = b[1] - a[1], len2 = ex * ex + ey * ey;
  const double t = len2 > 0 ? std::clamp(((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / len2, 0.0, 1.0) : 0;
  return std::hypot(p[0] - a[0] - t * ex, p[1] - a[1] - t * ey);
}

}  // namespace

std::vector<FloorPoint> convex_hull(std::vector<FloorPoint> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<FloorPoint> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

double distance_outside_hull_m(const std::vector<FloorPoint>& points, const FloorPoint& p) {
  const std::vector<FloorPoint> hull = convex_hull(points);
  if (hull.empty()) return std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return std::hypot(p[0] - hull[0][0], p[1] - hull[0][1]);
  bool inside = hull.size() >= 3;
  double nearest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < hull.size(); ++i) {
    const FloorPoint& a = hull[i];
    const FloorPoint& b = hull[(i + 1) % hull.size()];
    if (cross(a, b, p) < 0) inside = false;
    nearest = std::min(nearest, distance_to_segment(a, b, p));
  }
  return inside ? 0 : nearest;
}

}  // namespace puppetry::sim
