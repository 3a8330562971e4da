#include "metrics/strip.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "metrics/svg.h"
#include "motion/fk.h"

namespace puppetry::metrics {

namespace {

using motion::Vec3;

const char* kLeft = "#1f77b4";
const char* kRight = "#d62728";
const char* kCenter = "#555555";
const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string fmt(const char* pattern, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, pattern, v);
  return buf;
}

// Colour per joint: the side of the limb it belongs to.
std::vector<const char*> joint_colors(const motion::Skeleton& s, const motion::Roles& roles) {
  std::vector<const char*> color(s.joint_count(), kCenter);
  for (const motion::Effector& e : roles.effectors) {
    const char* c = e.side == motion::Side::Left ? kLeft : e.side == motion::Side::Right ? kRight : kCenter;
    for (int j : s.limb_chain(e.joint)) color[j] = c;
    std::vector<int> stack = {e.joint};
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      color[j] = c;
      for (int k : s.children(j)) stack.push_back(k);
    }
  }
  return color;
}

// The lowest of a foot's sole points: the joint and its end sites.
double foot_height(const motion::Poses& poses, const motion::Skeleton& s, int joint, int frame) {
  double h = poses.position(frame, joint).y();
  for (int e : s.end_sites_of(joint)) h = std::min(h, poses.position(frame, s.joint_count() + e).y());
  return h;
}

}  // namespace

std::string stick_strip_svg(const motion::Motion& m, const motion::Roles& roles, const motion::ContactLabels* contacts,
                            const StripOptions& o) {
  const motion::Skeleton& s = m.skeleton;
  const motion::Poses poses = motion::forward_kinematics(m);
  const int F = m.frame_count(), J = s.joint_count(), P = poses.points();
  const int panels = std::max(1, std::min(o.panels, F));
  const std::vector<int> feet = contacts ? contacts->feet : roles.feet();
  const double margin = 80, title_h = o.title.empty() ? 10 : 28, bar_h = 10;
  const double width = std::max(panels * o.panel_px, 480.0) + 2 * margin;
  const double plot_top = title_h + o.panel_px + 30, bars_top = plot_top + o.plot_height_px + 22;
  const double height = bars_top + feet.size() * (bar_h + 4) + 40;
  Svg svg(width, height);
  if (!o.title.empty()) svg.text(margin, 20, o.title, 14);
  // Frames: side view seen from the creature's left, following its root, one scale for all.
  std::vector<int> shown;
  for (int k = 0; k < panels; ++k) shown.push_back(panels == 1 ? 0 : static_cast<int>(std::lround(k * (F - 1.0) / (panels - 1))));
  // Forward is square to the left-right axis of the limbs (left minus right, crossed with up), so
  // it does not depend on how the rig orients its root; the root's +Z when no limb has a side.
  auto forward_of = [&](int f) {
    Vec3 lateral = Vec3::Zero();
    for (const motion::Effector& e : roles.effectors) {
      if (e.side != motion::Side::Center) lateral += (e.side == motion::Side::Left ? 1.0 : -1.0) * poses.position(f, e.joint);
    }
    Vec3 fwd = lateral.cross(Vec3::UnitY());
    fwd.y() = 0;
    if (fwd.norm() < 1e-6) fwd = motion::rotate(poses.rotation(f, 0), Vec3::UnitZ());
    fwd.y() = 0;
    return fwd.norm() > 1e-6 ? Vec3(fwd.normalized()) : Vec3(Vec3::UnitZ());
  };
  double extent = 1e-3;
  for (int f : shown) {
    const Vec3 fwd = forward_of(f), root = poses.position(f, 0);
    for (int p = 0; p < P; ++p) {
      const Vec3 d = poses.position(f, p) - root;
      extent = std::max({extent, 2 * std::abs(d.dot(fwd)), poses.position(f, p).y()});
    }
  }
  const double scale = 0.85 * o.panel_px / extent;
  const std::vector<const char*> color = joint_colors(s, roles);
  for (int k = 0; k < panels; ++k) {
    const int f = shown[k];
    const double cx = margin + (k + 0.5) * o.panel_px, floor_px = title_h + o.panel_px - 6;
    const Vec3 fwd = forward_of(f), root = poses.position(f, 0);
    auto at = [&](int p) {
      const Vec3 q = poses.position(f, p);
      return std::make_pair(cx + scale * (q - root).dot(fwd), floor_px - scale * q.y());
    };
    svg.line(cx - 0.48 * o.panel_px, floor_px, cx + 0.48 * o.panel_px, floor_px, "#999", 1);
    // Far side (right) first, then the middle, then the near side (left).
    for (const char* pass : {kRight, kCenter, kLeft}) {
      for (int j = 1; j < J; ++j) {
        if (color[j] != pass) continue;
        const auto [x1, y1] = at(s.joints[j].parent);
        const auto [x2, y2] = at(j);
        svg.line(x1, y1, x2, y2, pass, 2.5);
      }
      for (size_t e = 0; e < s.end_sites.size(); ++e) {
        if (color[s.end_sites[e].parent] != pass) continue;
        const auto [x1, y1] = at(s.end_sites[e].parent);
        const auto [x2, y2] = at(J + static_cast<int>(e));
        svg.line(x1, y1, x2, y2, pass, 2.5);
      }
    }
    if (contacts) {
      for (size_t i = 0; i < feet.size(); ++i) {
        if (!contacts->in_contact(static_cast<int>(i), f)) continue;
        int lowest = feet[i];
        for (int e : s.end_sites_of(feet[i])) {
          if (poses.position(f, J + e).y() < poses.position(f, lowest).y()) lowest = J + e;
        }
        const auto [x, y] = at(lowest);
        svg.circle(x, y, 3.5, "#2ca02c");
      }
    }
    svg.text(cx, floor_px + 16, fmt("t = %.2f s", f * m.frame_time_s), 10, "middle", "#444");
  }
  // Foot heights over time, then contact intervals per foot.
  const double plot_w = width - 2 * margin, seconds = std::max(1e-6, (F - 1) * m.frame_time_s);
  double top = 0.05;
  for (int foot : feet) {
    for (int f = 0; f < F; ++f) top = std::max(top, foot_height(poses, s, foot, f));
  }
  auto px = [&](double t) { return margin + plot_w * t / seconds; };
  auto py = [&](double h) { return plot_top + o.plot_height_px * (1 - std::max(h, 0.0) / top); };
  svg.rect(margin, plot_top, plot_w, o.plot_height_px, "#f6f6f6");
  for (int f : shown) svg.line(px(f * m.frame_time_s), plot_top, px(f * m.frame_time_s), plot_top + o.plot_height_px, "#ddd", 1);
  svg.text(margin - 4, plot_top + 4, fmt("%.2f m", top), 10, "end");
  svg.text(margin - 4, plot_top + o.plot_height_px, "0", 10, "end");
  svg.text(margin, plot_top - 6, "foot height above the floor", 11);
  const int step = std::max(1, F / 2000);
  for (size_t i = 0; i < feet.size(); ++i) {
    std::vector<std::pair<double, double>> pts;
    for (int f = 0; f < F; f += step) pts.push_back({px(f * m.frame_time_s), py(foot_height(poses, s, feet[i], f))});
    svg.polyline(pts, kPalette[i % 8], 1.5);
  }
  for (size_t i = 0; i < feet.size(); ++i) {
    const double y = bars_top + i * (bar_h + 4);
    svg.text(margin - 4, y + bar_h - 1, s.joints[feet[i]].name, 10, "end", kPalette[i % 8]);
    if (!contacts) continue;
    for (int f = 0; f < F;) {
      if (!contacts->in_contact(static_cast<int>(i), f)) {
        ++f;
        continue;
      }
      int e = f;
      while (e < F && contacts->in_contact(static_cast<int>(i), e)) ++e;
      svg.rect(px(f * m.frame_time_s), y, std::max(1.0, px((e - 1) * m.frame_time_s) - px(f * m.frame_time_s)), bar_h,
               kPalette[i % 8], 0.8);
      f = e;
    }
  }
  const double axis_y = bars_top + feet.size() * (bar_h + 4) + 14;
  for (int k = 0; k <= 5; ++k) {
    const double t = seconds * k / 5;
    svg.text(px(t), axis_y, fmt("%.1f s", t), 10, "middle", "#444");
  }
  svg.text(margin + plot_w, axis_y + 14, "contact intervals (bars) from motion::label_contacts", 10, "end", "#666");
  return svg.str();
}

}  // namespace puppetry::metrics
