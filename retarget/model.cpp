#include "retarget/model.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "retarget/tensor_file.h"

namespace puppetry::retarget {

namespace {

using nlohmann::json;

constexpr char kMagic[] = "PUPPETRY-AE\n";
constexpr char kKind[] = "autoencoder model";

json spec_json(const ModelSpec& s) {
  json j;
  j["species"] = s.species;
  j["skeleton_bvh"] = motion::format_bvh(motion::rest_motion(s.skeleton, 1, 1.0 / s.fps));
  j["primal"] = s.primal;
  j["dropped"] = s.dropped;
  j["dummies"] = s.dummies;
  j["neighbour_distance"] = s.neighbour_distance;
  json references = json::array();
  for (const motion::Quat& r : s.heading.reference) references.push_back({r.w, r.x, r.y, r.z});
  j["heading"] = {{"axis", s.heading.axis}, {"reference", references}};
  j["channels"] = s.network.channels;
  j["kernel"] = s.network.kernel;
  j["downsample_levels"] = s.network.downsample_levels;
  j["fps"] = s.fps;
  j["window_frames"] = s.window_frames;
  return j;
}

ModelSpec spec_from_json(const json& j, const std::string& path) {
  ModelSpec s;
  s.species = j.at("species").get<std::string>();
  s.skeleton = motion::parse_bvh(j.at("skeleton_bvh").get<std::string>(), path + " (skeleton)").skeleton;
  s.primal = j.at("primal").get<std::vector<std::string>>();
  s.dropped = j.at("dropped").get<std::vector<std::string>>();
  s.dummies = j.value("dummies", std::vector<std::string>{});
  s.neighbour_distance = j.at("neighbour_distance").get<int>();
  s.heading.axis = j.at("heading").at("axis").get<int>();
  if (s.heading.axis < 0 || s.heading.axis > 2) throw motion::Error(path + ": bad heading axis in the model header");
  for (const std::vector<double>& r : j.at("heading").at("reference").get<std::vector<std::vector<double>>>()) {
    if (r.size() != 4) throw motion::Error(path + ": bad joint reference in the model header's heading frame");
    s.heading.reference.push_back({r[0], r[1], r[2], r[3]});
  }
  if (s.heading.reference.size() != s.skeleton.joints.size())
    throw motion::Error(path + ": the model header's heading frame has " + std::to_string(s.heading.reference.size()) +
                        " joint references for a skeleton of " + std::to_string(s.skeleton.joints.size()) + " joints");
  s.network.channels = j.at("channels").get<std::vector<int>>();
  s.network.kernel = j.at("kernel").get<int>();
  s.network.downsample_levels = j.at("downsample_levels").get<int>();
  s.fps = j.at("fps").get<double>();
  s.window_frames = j.at("window_frames").get<int>();
  return s;
}

json record_json(const TrainingRecord& r) {
  return {{"steps", r.steps},
          {"epochs", r.epochs},
          {"seconds", r.seconds},
          {"seed", r.seed},
          {"best_validation_loss", r.best_validation_loss},
          {"best_validation_mpjpe_percent", r.best_validation_mpjpe_percent},
          {"train_files", r.train_files},
          {"validation_files", r.validation_files},
          {"test_files", r.test_files}};
}

TrainingRecord record_from_json(const json& j) {
  TrainingRecord r;
  r.steps = j.at("steps").get<long long>();
  r.epochs = j.at("epochs").get<int>();
  r.seconds = j.at("seconds").get<double>();
  r.seed = j.at("seed").get<unsigned long long>();
  r.best_validation_loss = j.at("best_validation_loss").get<double>();
  r.best_validation_mpjpe_percent = j.at("best_validation_mpjpe_percent").get<double>();
  r.train_files = j.at("train_files").get<std::vector<std::string>>();
  r.validation_files = j.at("validation_files").get<std::vector<std::string>>();
  r.test_files = j.at("test_files").get<std::vector<std::string>>();
  return r;
}

int joint_named(const motion::Skeleton& s, const std::string& name, const char* what) {
  const int j = s.find(name);
  if (j < 0) throw motion::Error(std::string("autoencoder: ") + what + " joint '" + name + "' is not in the skeleton");
  return j;
}

}  // namespace

AeModel make_model(const ModelSpec& spec) {
  spec.skeleton.validate();
  if (spec.fps <= 0) throw motion::Error("autoencoder: fps must be positive");
  AeModel m;
  m.spec = spec;
  PoolingOptions options;
  options.neighbour_distance = spec.neighbour_distance;
  for (const std::string& name : spec.dropped) options.dropped.push_back(joint_named(spec.skeleton, name, "dropped"));
  for (const std::string& name : spec.dummies)
    if (spec.skeleton.joints[joint_named(spec.skeleton, name, "dummy")].parent != 0)
      throw motion::Error("autoencoder: dummy joint '" + name + "' must hang from the root");
  std::vector<int> primal;
  for (const std::string& name : spec.primal) primal.push_back(joint_named(spec.skeleton, name, "primal"));
  m.plan = pooling_plan(parents_of(spec.skeleton), primal, options);
  m.joints = m.plan.levels[0].joint;
  m.net = Autoencoder(m.plan, spec.network);
  m.spec.network = m.net->config();  // with the default channels filled in
  if (spec.window_frames < m.net->frame_multiple() || spec.window_frames % m.net->frame_multiple() != 0)
    throw motion::Error("autoencoder: the window (" + std::to_string(spec.window_frames) + " frames) must be a multiple of " +
                        std::to_string(m.net->frame_multiple()));
  return m;
}

void save_model(const std::string& path, const AeModel& model, const CheckpointState* checkpoint) {
  TensorFile file;
  for (const auto& p : model.net->named_parameters()) file.tensors.emplace_back(p.key(), p.value());
  for (const auto& b : model.net->named_buffers()) file.tensors.emplace_back(b.key(), b.value());
  if (checkpoint)
    for (const auto& [name, t] : checkpoint->tensors) file.tensors.emplace_back("checkpoint/" + name, t);
  json header;
  header["spec"] = spec_json(model.spec);
  header["training"] = record_json(model.record);
  if (checkpoint) header["checkpoint"] = json::parse(checkpoint->json);
  file.header_json = header.dump();
  write_tensor_file(path, kMagic, kModelFileVersion, file);
}

AeModel load_model(const std::string& path, CheckpointState* checkpoint) {
  const TensorFile file = read_tensor_file(path, kMagic, kModelFileVersion, kKind);
  AeModel m;
  try {
    const json header = json::parse(file.header_json);
    m = make_model(spec_from_json(header.at("spec"), path));
    m.record = record_from_json(header.at("training"));
    if (checkpoint && header.contains("checkpoint")) checkpoint->json = header.at("checkpoint").dump();
  } catch (const json::exception& e) {
    throw motion::Error(path + ": bad " + std::string(kKind) + " header: " + e.what());
  }
  std::map<std::string, torch::Tensor> own;
  for (const auto& p : m.net->named_parameters()) own[p.key()] = p.value();
  for (const auto& b : m.net->named_buffers()) own[b.key()] = b.value();
  load_tensors(own, file, path, checkpoint ? &checkpoint->tensors : nullptr);
  return m;
}

void check_fits(const AeModel& model, const motion::Motion& motion, const std::string& source) {
  const motion::Skeleton& a = model.spec.skeleton;
  const motion::Skeleton& b = motion.skeleton;
  const std::string who = "the " + model.spec.species + " model";
  // The dummies are the skeleton's last joints: a clip of the species may come without them.
  const int without = a.joint_count() - static_cast<int>(model.spec.dummies.size());
  if (b.joint_count() != a.joint_count() && b.joint_count() != without)
    throw motion::Error(source + ": " + std::to_string(b.joint_count()) + " joints, but " + who + " has " +
                        std::to_string(without) + " (" + a.joints[0].name + " …): another skeleton");
  for (int j = 0; j < b.joint_count(); ++j) {
    if (a.joints[j].name != b.joints[j].name || a.joints[j].parent != b.joints[j].parent)
      throw motion::Error(source + ": joint " + std::to_string(j) + " is '" + b.joints[j].name + "' where " + who +
                          " has '" + a.joints[j].name + "': another skeleton");
  }
}

motion::Motion with_dummies(const AeModel& model, motion::Motion motion) {
  const motion::Skeleton& s = model.spec.skeleton;
  for (const std::string& name : model.spec.dummies) {
    if (motion.skeleton.find(name) >= 0) continue;
    const motion::Joint& dummy = s.joints[s.find(name)];
    motion = motion::add_leaf_joint(motion, name, dummy.parent, dummy.offset);
  }
  return motion;
}

motion::Motion without_dummies(const AeModel& model, motion::Motion motion) {
  return model.spec.dummies.empty() ? motion : motion::remove_joints(motion, model.spec.dummies);
}

}  // namespace puppetry::retarget
