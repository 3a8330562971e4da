// An independent BVH reader + FK for tests: token stream, rotation matrices, no quaternions and no
// code shared with the library. World positions of joints then end sites (in file order of the
// library: joints in file order, end sites in file order), in file units.
#pragma once
#include <Eigen/Geometry>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace puppetry::test {

struct ReferencePoses {
  std::vector<std::string> joint_names;
  int points = 0;
  std::vector<std::vector<Eigen::Vector3d>> frames;  // [frame][point]
};

inline ReferencePoses reference_fk(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  std::istringstream in(text.str());
  struct Node {
    int parent;
    Eigen::Vector3d offset;
    std::vector<std::string> channels;
    bool end_site;
  };
  std::vector<Node> nodes;
  std::vector<int> stack;
  std::vector<std::string> names;
  std::string tok;
  while (in >> tok && tok != "MOTION") {
    if (tok == "ROOT" || tok == "JOINT") {
      std::string name;
      in >> name;
      names.push_back(name);
      nodes.push_back({stack.empty() ? -1 : stack.back(), Eigen::Vector3d::Zero(), {}, false});
    } else if (tok == "End") {
      in >> tok;  // Site
      nodes.push_back({stack.back(), Eigen::Vector3d::Zero(), {}, true});
    } else if (tok == "{") {
      stack.push_back(static_cast<int>(nodes.size()) - 1);
    } else if (tok == "}") {
      stack.pop_back();
    } else if (tok == "OFFSET") {
      Eigen::Vector3d& o = nodes[stack.back()].offset;
      in >> o.x() >> o.y() >> o.z();
    } else if (tok == "CHANNELS") {
      int n;
      in >> n;
      nodes[stack.back()].channels.resize(n);
      for (auto& c : nodes[stack.back()].channels) in >> c;
    }
  }
  int frames;
  double frame_time;
  in >> tok >> frames >> tok >> tok >> frame_time;  // Frames: N Frame Time: t
  // Output order: joints in file order, then end sites in file order.
  std::vector<int> joint_nodes, site_nodes;
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i) (nodes[i].end_site ? site_nodes : joint_nodes).push_back(i);
  ReferencePoses out;
  out.joint_names = names;
  out.points = static_cast<int>(nodes.size());
  for (int f = 0; f < frames; ++f) {
    std::vector<Eigen::Matrix3d> rot(nodes.size(), Eigen::Matrix3d::Identity());
    std::vector<Eigen::Vector3d> pos(nodes.size(), Eigen::Vector3d::Zero());
    for (size_t i = 0; i < nodes.size(); ++i) {
      Eigen::Vector3d local = nodes[i].offset;
      Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
      for (const std::string& c : nodes[i].channels) {
        double v;
        in >> v;
        const int axis = c[0] - 'X';
        if (c.find("position") != std::string::npos) local[axis] = v;  // replaces the offset
        else r = r * Eigen::AngleAxisd(v * M_PI / 180, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      }
      const int p = nodes[i].parent;
      rot[i] = p < 0 ? r : rot[p] * r;
      pos[i] = p < 0 ? local : Eigen::Vector3d(pos[p] + rot[p] * local);
    }
    std::vector<Eigen::Vector3d> points;
    for (int i : joint_nodes) points.push_back(pos[i]);
    for (int i : site_nodes) points.push_back(pos[i]);
    out.frames.push_back(points);
  }
  return out;
}

}  // namespace puppetry::test
