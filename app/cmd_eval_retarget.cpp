// puppetry eval-retarget: every method on every clip, judged by one yardstick (transfer/yardstick.h):
// ground truth on held-out procedural pairs, fidelity to real sources, plausibility, realism
// against real mocap, the round trip and the cost. Writes eval.json and index.html.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "models/pairs.h"
#include "motion/bvh.h"
#include "motion/edit.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/normalise.h"
#include "transfer/retarget.h"
#include "transfer/source.h"
#include "transfer/yardstick.h"

namespace puppetry::app {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

struct EvalCommand {
  std::string data, output, models, contacts = "source", root = "source";
  std::vector<std::string> methods = {"kinematic", "gait"};
  std::vector<std::string> examples;
  bool sim = false;
  int threads = 2;
};

// One retarget to judge: a source (file or procedural), a target, a method.
struct Job {
  std::string direction, method, clip, source_spec, target, truth_file;
  bool real = false;
  std::string source_creature;  // a procedural source's built-in creature ("" for a file)
};

std::string data_dir(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("PUPPETRY_DATA"); env && *env) return env;
  return "../shared/data";
}

std::vector<std::string> bvh_files(const fs::path& dir, const std::string& prefix = "") {
  std::vector<std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".bvh" && name.rfind(prefix, 0) == 0) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The species' real motion as realism features (every clip standing, facing +Z).
transfer::RealismSet species_set(const std::vector<std::string>& files, double fps) {
  std::vector<std::vector<std::vector<double>>> clips;
  for (const std::string& f : files) {
    const transfer::Source s = transfer::prepare_source(motion::normalise(motion::read_bvh(f)), f);
    const motion::Motion m = transfer::on_standing_skeleton(motion::resample(s.motion, fps), s.body.roles);
    clips.push_back(transfer::realism_frames(m, s.body.roles, motion::leg_length(m.skeleton, s.body.roles)));
  }
  return transfer::realism_set(clips, fps);
}

Json finite_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

}  // namespace

Runner add_eval_retarget_command(CLI::App& app) {
  auto o = std::make_shared<EvalCommand>();
  CLI::App* cmd = app.add_subcommand("eval-retarget", "Judge retargeting methods on held-out pairs and real clips: eval.json, index.html");
  cmd->add_option("--data", o->data, "The shared data folder (default: $PUPPETRY_DATA, else ../shared/data)");
  cmd->add_option("--methods", o->methods, "Methods to judge")->delimiter(',')->capture_default_str();
  cmd->add_option("--root", o->root, "Neural methods: the root travels as the source's, scaled (source), or as decoded (network)")
      ->check(CLI::IsMember({"source", "network"}))->capture_default_str();
  cmd->add_option("--contacts", o->contacts, "Neural methods: feet locked on the source's stances or their own")
      ->check(CLI::IsMember({"source", "own"}))->capture_default_str();
  cmd->add_option("--examples", o->examples, "examples method: each target's example clips, SPECIES=PATH (BVH files or folders); "
                                             "default: its built-in gaits")->delimiter(',');
  cmd->add_option("--models", o->models, "Neural methods: the models folder (default $PUPPETRY_MODELS, else ./models)");
  cmd->add_flag("--sim", o->sim, "Run the tracking rollouts in each validation (survival; minutes)");
  cmd->add_option("--threads", o->threads, "Jobs in parallel")->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Output folder")->required();
  return [o]() {
    for (const std::string& m : o->methods) {
      const std::vector<std::string> known = transfer::method_names();
      if (std::find(known.begin(), known.end(), m) == known.end()) throw motion::Error("--methods: unknown method '" + m + "'");
    }
    if (o->threads < 1) throw motion::Error("--threads: must be at least 1");
    const fs::path out(o->output), data(data_dir(o->data));
    fs::create_directories(out);
    const auto started = std::chrono::steady_clock::now();
    // Held-out truth: seeds, Froude numbers and a duration no demo or training run uses. Human
    // and dog both ways; each onto the hexapod (no hexapod drives anything: it is no one's source).
    struct TruthSet {
      std::string a, b;
      bool both_ways;
    };
    std::vector<std::pair<TruthSet, models::PairSet>> truths;
    for (const TruthSet& t : {TruthSet{"human", "dog", true}, TruthSet{"human", "hexapod", false}, TruthSet{"dog", "hexapod", false}}) {
      models::PairOptions po;
      po.creature_a = t.a, po.creature_b = t.b;
      po.gaits = {"walk", "trot"};
      po.froudes = {0.22, 0.5};
      po.phases = {0, 0.5};
      po.seconds = 7;
      po.fps = 60;
      po.seed = 9001;
      po.out_dir = (out / (t.b == "dog" ? "truth" : "truth-" + t.a + "-" + t.b)).string();
      truths.emplace_back(t, models::write_pairs(po));
    }
    std::vector<Job> jobs;
    size_t pair_count = 0;
    for (const auto& [t, set] : truths) pair_count += set.pairs.size();
    for (const std::string& method : o->methods) {
      for (const auto& [t, set] : truths) {
        const fs::path dir = fs::path(set.manifest_path).parent_path();
        for (const models::Pair& p : set.pairs) {
          const std::string name = p.gait_class + "-Fr" + std::to_string(p.froude).substr(0, 4) + "-ph" + std::to_string(p.phase).substr(0, 3);
          jobs.push_back({"pairs " + t.a + " -> " + t.b, method, name, (dir / p.a.file).string(), t.b, (dir / p.b.file).string(), false, t.a});
          if (t.both_ways)
            jobs.push_back({"pairs " + t.b + " -> " + t.a, method, name, (dir / p.b.file).string(), t.a, (dir / p.a.file).string(), false, t.b});
        }
      }
      for (const std::string& f : bvh_files(data / "cmu-cgspeed-mb")) {
        jobs.push_back({"human -> dog", method, fs::path(f).stem().string(), f, "dog", "", true, ""});
        jobs.push_back({"human -> hexapod", method, fs::path(f).stem().string(), f, "hexapod", "", true, ""});
      }
      for (const std::string& f : bvh_files(data / "mesh2motion-cc0" / "bvh", "human_"))
        jobs.push_back({"human -> dog", method, fs::path(f).stem().string(), f, "dog", "", true, ""});
      for (const std::string& f : bvh_files(data / "mann-dog" / "bvh"))
        jobs.push_back({"dog -> human", method, fs::path(f).stem().string(), f, "human", "", true, ""});
    }
    std::fprintf(stderr, "eval-retarget: %zu pairs, %zu jobs; realism sets from %s\n", pair_count, jobs.size(), data.c_str());
    fs::create_directories(out / "sources");
    for (const Job& job : jobs) {
      const fs::path strip = out / "sources" / (job.clip + ".svg");
      if (!job.real || fs::exists(strip)) continue;
      const transfer::Source s = transfer::prepare_source(motion::normalise(motion::read_bvh(job.source_spec)), job.source_spec);
      write_strip(strip.string(), s.motion, s.body.roles, job.clip + " (source)");
    }
    std::map<std::string, transfer::RealismSet> realism;
    realism["dog"] = species_set(bvh_files(data / "mann-dog" / "bvh"), 30);
    realism["human"] = species_set(bvh_files(data / "cmu-cgspeed-mb"), 30);
    std::vector<Json> rows(jobs.size());
    std::atomic<size_t> next{0}, done{0};
    std::mutex progress;
    auto worker = [&]() {
      for (size_t i = next++; i < jobs.size(); i = next++) {
        const Job& job = jobs[i];
        // The truth's files by their place in the output, so two runs' eval.json differ only in their timings.
        Json row = {{"direction", job.direction}, {"method", job.method}, {"clip", job.clip},
                    {"source", job.real ? job.source_spec : fs::relative(job.source_spec, out).string()}};
        std::string slug = job.direction;
        for (char& ch : slug) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
        const fs::path dir = out / slug / job.method;
        fs::create_directories(dir);
        const std::string bvh = (dir / (job.clip + ".bvh")).string();
        try {
          const std::string creature = job.real ? "" : job.source_creature;
          const motion::Motion raw = job.real ? motion::normalise(motion::read_bvh(job.source_spec)) : motion::read_bvh(job.source_spec);
          const transfer::Source source = transfer::prepare_source(raw, job.source_spec, "", creature);
          const transfer::Body target = transfer::load_body(job.target);
          const transfer::Correspondence c = transfer::correspond(source.body, target);
          transfer::RetargetOptions ro;
          ro.method = job.method;
          ro.models = models_dir(o->models);
          ro.contacts = o->contacts;
          ro.neural_root = o->root;
          ro.examples = o->examples;
          const auto t0 = std::chrono::steady_clock::now();
          const transfer::RetargetResult r = transfer::retarget(source.motion, source.body, target, c, ro);
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          row["cost_s_per_10s"] = seconds * 10 / std::max(1e-9, source.motion.duration_s());
          motion::write_bvh(r.motion, bvh);
          write_strip((dir / (job.clip + ".svg")).string(), r.motion, target.roles, job.clip + " -> " + target.name + " (" + job.method + ")");
          row["output"] = fs::relative(bvh, out).string();
          row["strip"] = fs::relative(dir / (job.clip + ".svg"), out).string();
          if (!job.real) {
            const transfer::TruthErrors e = transfer::truth_errors(r.motion, motion::read_bvh(job.truth_file), target.roles);
            row["truth"] = {{"mpjpe_percent", e.mpjpe_percent}, {"contact_f1", e.contact_f1},
                            {"stride_frequency_error", e.stride_frequency_error}, {"speed_error", e.speed_error}};
            row["oracle"] = job.method == "gait";
          } else {
            ValidateRequest v;
            v.source = job.source_spec;
            v.creature = job.target;
            v.input_canonical = true;
      v.no_sim = !o->sim;
            v.batch_mode = true;
            const fs::path report = dir / job.clip;
            const ValidationOutcome a = g_validate_runner(v, bvh, report.string());
            row["report"] = fs::relative(report / "report.html", out).string();
            if (fs::exists(report / "sheet.png")) row["sheet"] = fs::relative(report / "sheet.png", out).string();
            row["verdict"] = a.verdict;
            Json metrics_json;
            for (const ValidationOutcome::Entry& m : a.metrics) metrics_json[m.id] = {{"value", finite_or_null(m.value)}, {"verdict", m.verdict}};
            row["metrics"] = metrics_json;
            for (const char* id : {"contact_correlation", "stride_frequency_ratio", "speed_ratio"}) row["fidelity"][id] = finite_or_null(a.value(id));
            const transfer::PathAgreement pa = transfer::path_agreement(r.motion, target.roles, source.motion, source.body.roles, r.summary.length_scale);
            row["fidelity"]["turn_error_deg"] = pa.turn_error_deg;
            row["fidelity"]["curvature_error"] = pa.curvature_error;
            if (realism.count(job.target) && !realism[job.target].windows.empty()) {
              const motion::Motion m30 = motion::resample(r.motion, 30);
              const transfer::Realism re = transfer::realism(realism[job.target],
                  transfer::realism_frames(m30, target.roles, motion::leg_length(target.skeleton, target.roles)), 30);
              // A clip shorter than one window (a second) is not judged: no figure, not a zero.
              row["realism"] = re.windows > 0 ? Json{{"ratio", re.ratio}, {"frechet", re.frechet}, {"windows", re.windows}}
                                              : Json{{"ratio", nullptr}, {"frechet", nullptr}, {"windows", 0}};
            }
            if (job.method != "gait") try {
              // The round trip onto the source's own body. The neural methods come back to their
              // species' skeleton: the original is then the source on it (the kinematic method's).
              const bool neural = std::count(transfer::neural_method_names().begin(), transfer::neural_method_names().end(), job.method) > 0;
              const transfer::Body home = neural ? transfer::load_body(job.direction.substr(0, job.direction.find(' '))) : source.body;
              const transfer::Source back_src = transfer::prepare_source(r.motion, "out", "", job.target);
              const transfer::Correspondence cb = transfer::correspond(back_src.body, home);
              const transfer::RetargetResult back = transfer::retarget(back_src.motion, back_src.body, home, cb, ro);
              transfer::RetargetOptions onto = ro;
              onto.method = "kinematic", onto.fps = back.motion.fps();
              const motion::Motion original =
                  neural ? transfer::retarget_kinematic(source.motion, source.body, home, transfer::correspond(source.body, home), onto).motion
                         : transfer::on_standing_skeleton(source.motion, source.body.roles);
              row["cycle_mpjpe_percent"] = transfer::cycle_mpjpe_percent(original, back.motion);
            } catch (const motion::Error& e) {
              row["cycle_error"] = e.what();
            }
          }
        } catch (const std::exception& e) {
          row["error"] = e.what();
        }
        rows[i] = row;
        const std::lock_guard<std::mutex> lock(progress);
        std::fprintf(stderr, "[%zu/%zu] %s %s %s%s\n", ++done, jobs.size(), job.direction.c_str(), job.method.c_str(), job.clip.c_str(),
                     row.contains("error") ? (" error: " + row["error"].get<std::string>()).c_str() : "");
      }
    };
    std::vector<std::thread> threads;
    for (int t = 0; t < o->threads; ++t) threads.emplace_back(worker);
    for (std::thread& t : threads) t.join();
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    Json eval = {{"version", 1}, {"data", data.string()}, {"simulated", o->sim}, {"seconds", total_s}, {"rows", rows}};
    // Per direction and method: means of each column over its clips.
    Json summary;
    for (const Json& row : rows) {
      const std::string key = row["direction"].get<std::string>() + " | " + row["method"].get<std::string>();
      Json& s = summary[key];
      if (s.is_null()) s = {{"clips", 0}, {"sum", Json::object()}, {"n", Json::object()}};
      s["clips"] = s.value("clips", 0) + 1;
      if (row.contains("error")) { s["errors"] = s.value("errors", 0) + 1; continue; }
      auto add = [&](const std::string& name, const Json& v) {
        if (v.is_number()) s["sum"][name] = s["sum"].value(name, 0.0) + v.get<double>(), s["n"][name] = s["n"].value(name, 0) + 1;
      };
      if (row.contains("truth")) for (auto& [k, v] : row["truth"].items()) add(k, v);
      if (row.contains("fidelity")) for (auto& [k, v] : row["fidelity"].items()) add(k, v);
      if (row.contains("realism")) add("realism_ratio", row["realism"]["ratio"]), add("frechet", row["realism"]["frechet"]);
      if (row.contains("cycle_mpjpe_percent")) add("cycle_mpjpe_percent", row["cycle_mpjpe_percent"]);
      add("cost_s_per_10s", row.value("cost_s_per_10s", Json()));
      if (row.contains("metrics")) {
        for (const char* id : {"penetration", "foot_slip", "skate_ratio", "residual_force", "survival", "jitter"})
          if (row["metrics"].contains(id)) add(id, row["metrics"][id]["value"]);
        if (!s.contains("verdicts")) s["verdicts"] = {{"pass", 0}, {"warn", 0}, {"fail", 0}};
        s["verdicts"][row["verdict"].get<std::string>()] = s["verdicts"][row["verdict"].get<std::string>()].get<int>() + 1;
      }
      if (row.contains("oracle")) s["oracle"] = row["oracle"];
    }
    for (auto& [key, s] : summary.items()) {
      for (auto& [k, v] : s["sum"].items()) s["mean"][k] = v.get<double>() / s["n"][k].get<int>();
      s.erase("sum"), s.erase("n");
    }
    eval["summary"] = summary;
    motion::write_file_atomic((out / "eval.json").string(), eval.dump(1) + "\n");
    motion::write_file_atomic((out / "index.html").string(), eval_html(eval));
    std::printf("%s", eval_table(eval).c_str());
    std::fprintf(stderr, "eval-retarget: %.0f s; %s\n", total_s, (out / "index.html").c_str());
    return kExitOk;
  };
}

}  // namespace puppetry::app
