// The physics witness, measured: clean clips (every built-in gait of the human, dog and hexapod,
// turning, starting and stopping, and the real MANN and CMU clips) against the corruption set
// made from the built-in ones (validate/corruption.h). Prints, as Markdown: survival and assist
// effort on clean and broken motion, how often each corruption's own metric catches it, and the
// area under the ROC curve of the overall verdict. A timed CLI run, not a Google Benchmark:
//   bench_witness [--no-sim] [--threads N] [--json FILE] [--only NAME]   (NAME: clips whose name contains it)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_data.h"
#include "models/creature.h"
#include "models/gait.h"
#include "motion/bvh.h"
#include "motion/file_io.h"
#include "motion/normalise.h"
#include "validate/corruption.h"
#include "validate/plausibility.h"
#include "validate/subject.h"

using namespace puppetry;

namespace {

struct Case {
  std::string name, kind;  // kind: "clean" or the corruption's name
  validate::Subject subject;
  std::vector<std::string> caught_by;
};

struct Row {
  std::string name, kind, verdict, failure;
  double survival = std::nan(""), assist = std::nan(""), seconds = 0;
  bool caught = false;  // (broken) one of its own metrics does not pass
  bool measurable = false;  // (broken) one of its own metrics applies to this clip
  std::string by;       // which
};

validate::Subject builtin(const std::string& creature, const std::string& gait, double yaw_deg_s, bool start_stop) {
  const models::Creature c = models::load_creature(creature);
  models::GaitOptions o;
  o.gait = gait;
  o.seconds = 6;
  o.yaw_rate_rad_s = yaw_deg_s * M_PI / 180;
  o.start = o.stop = start_stop;
  return validate::subject_of(models::generate_gait(c, o).motion, creature, gait);
}

double auc(const std::vector<double>& clean, const std::vector<double>& broken) {
  double wins = 0;
  for (double b : broken)
    for (double c : clean) wins += b > c ? 1 : b == c ? 0.5 : 0;
  return clean.empty() || broken.empty() ? std::nan("") : wins / (clean.size() * broken.size());
}

}  // namespace

int main(int argc, char** argv) {
  bool simulate = true;
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::string json_path, only;  // only: clips whose name contains it
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-sim")) simulate = false;
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
    else return std::fprintf(stderr, "usage: bench_witness [--no-sim] [--threads N] [--json FILE] [--only NAME]\n"), 2;
  }
  std::vector<Case> cases;
  const std::map<std::string, std::vector<std::string>> gaits = {
      {"human", {"idle", "walk", "jog", "run", "sit"}}, {"dog", {"idle", "walk", "trot", "canter", "gallop", "sit"}},
      {"hexapod", {"idle", "wave", "tripod"}}};
  std::vector<Case> clean_builtin;
  for (const auto& [creature, list] : gaits) {
    const std::string walk = creature == "hexapod" ? "tripod" : "walk";
    for (const std::string& g : list) clean_builtin.push_back({creature + " " + g, "clean", builtin(creature, g, 0, false), {}});
    clean_builtin.push_back({creature + " " + walk + " turning", "clean", builtin(creature, walk, 30, false), {}});
    clean_builtin.push_back({creature + " " + walk + " start-stop", "clean", builtin(creature, walk, 0, true), {}});
  }
  for (const Case& c : clean_builtin) {
    cases.push_back(c);
    for (const validate::CorruptionKind& k : validate::corruption_kinds()) {
      Case broken = c;
      broken.kind = k.name;
      broken.caught_by = k.caught_by;
      broken.subject.motion = validate::corrupt(c.subject.motion, c.subject.roles, c.subject.leg_m, k.kind);
      cases.push_back(std::move(broken));
    }
  }
  for (const char* folder : {"mann-dog/bvh", "cmu-cgspeed-mb"}) {
    const std::string dir = bench::data_root() + "/" + folder;
    if (!std::filesystem::is_directory(dir)) continue;
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".bvh") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const std::string& f : files) {
      const std::string name = std::filesystem::path(f).stem().string();
      cases.push_back({name, "clean", validate::subject_of(motion::normalise(motion::read_bvh(f)), "", name), {}});
    }
  }
  if (!only.empty()) cases.erase(std::remove_if(cases.begin(), cases.end(), [&](const Case& c) { return c.name.find(only) == std::string::npos; }), cases.end());
  std::vector<Row> rows(cases.size());
  std::atomic<size_t> next{0}, done{0};
  std::mutex print;
  const auto t0 = std::chrono::steady_clock::now();
  auto work = [&]() {
    for (size_t i = next++; i < cases.size(); i = next++) {
      const Case& c = cases[i];
      validate::AnalysisOptions o;
      o.simulate = simulate;
      o.froude_leg_m = c.subject.leg_m;
      o.predictive_options.threads = o.search_options.threads = 1;  // the clips run in parallel instead
      const auto start = std::chrono::steady_clock::now();
      Row r;
      r.name = c.name, r.kind = c.kind;
      try {
        const validate::ClipAnalysis a = validate::analyse_clip(c.subject.motion, c.subject.spec, c.subject.roles, o);
        r.verdict = validate::verdict_name(a.verdict);
        r.failure = a.failure;
        if (const validate::Metric* s = a.find("survival")) r.survival = s->value;
        if (const validate::Metric* s = a.find("assist_effort")) r.assist = s->value;
        for (const std::string& id : c.caught_by) {
          const validate::Metric* m = a.find(id);
          if (m && m->applicable) r.measurable = true;
          if (m && m->applicable && m->verdict != validate::Verdict::Pass) r.caught = true, r.by += (r.by.empty() ? "" : ",") + id;
        }
      } catch (const std::exception& e) {
        r.verdict = "error", r.failure = e.what();
      }
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      rows[i] = r;
      const std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr, "[%zu/%zu] %-28s %-18s %s\n", ++done, cases.size(), c.name.c_str(), c.kind.c_str(), r.verdict.c_str());
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < threads; ++k) pool.emplace_back(work);
  for (std::thread& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  auto level = [](const Row& r) { return r.verdict == "fail" || r.verdict == "error" ? 2.0 : r.verdict == "warn" ? 1.0 : 0.0; };
  std::vector<double> clean_levels, broken_levels;
  std::map<std::string, std::vector<const Row*>> by_kind;
  for (const Row& r : rows) {
    (r.kind == "clean" ? clean_levels : broken_levels).push_back(level(r));
    by_kind[r.kind].push_back(&r);
  }
  std::printf("%zu clips (%zu clean, %zu broken), %s, %u threads, %.0f s wall\n\n", rows.size(), clean_levels.size(),
              broken_levels.size(), simulate ? "with rollouts" : "no rollouts", threads, wall);
  std::printf("| set | clips | pass / warn / fail | caught by its own metric (where it applies) | mean survival | median assist effort (m·g) |\n|---|---|---|---|---|---|\n");
  for (const auto& [kind, list] : by_kind) {
    int p = 0, w = 0, f = 0, caught = 0, measurable = 0;
    std::vector<double> surv, assist;
    for (const Row* r : list) {
      p += r->verdict == "pass", w += r->verdict == "warn", f += r->verdict == "fail" || r->verdict == "error";
      caught += r->caught, measurable += r->measurable;
      if (std::isfinite(r->survival)) surv.push_back(r->survival);
      if (std::isfinite(r->assist)) assist.push_back(r->assist);
    }
    double mean_surv = 0;
    for (double s : surv) mean_surv += s / surv.size();
    std::sort(assist.begin(), assist.end());
    char caught_text[32] = "—", surv_text[16] = "—", assist_text[16] = "—";
    if (kind != "clean") std::snprintf(caught_text, sizeof caught_text, "%d/%d", caught, measurable);
    if (!surv.empty()) std::snprintf(surv_text, sizeof surv_text, "%.2f", mean_surv);
    if (!assist.empty()) std::snprintf(assist_text, sizeof assist_text, "%.2f", assist[assist.size() / 2]);
    std::printf("| %s | %zu | %d / %d / %d | %s | %s | %s |\n", kind.c_str(), list.size(), p, w, f, caught_text, surv_text, assist_text);
  }
  std::printf("\nAUC of the verdict (fail > warn > pass), broken against clean: %.3f\n", auc(clean_levels, broken_levels));
  std::printf("\n| clean clip | verdict | survival | fell because |\n|---|---|---|---|\n");
  for (const Row& r : rows) {
    if (r.kind == "clean") std::printf("| %s | %s | %.2f | %s |\n", r.name.c_str(), r.verdict.c_str(), r.survival, r.failure.c_str());
  }
  std::printf("\n| missed corruption | clip | verdict |\n|---|---|---|\n");
  for (const Row& r : rows) {
    if (r.kind != "clean" && !r.caught)
      std::printf("| %s | %s | %s%s |\n", r.kind.c_str(), r.name.c_str(), r.verdict.c_str(), r.measurable ? "" : " (its metrics do not apply)");
  }
  if (!json_path.empty()) {
    nlohmann::json out = nlohmann::json::array();
    for (const Row& r : rows) {
      out.push_back({{"clip", r.name}, {"set", r.kind}, {"verdict", r.verdict}, {"caught_by", r.by}, {"seconds", r.seconds},
                     {"survival", std::isfinite(r.survival) ? nlohmann::json(r.survival) : nlohmann::json(nullptr)}});
    }
    motion::write_file_atomic(json_path, out.dump(1) + "\n");
  }
  return 0;
}
