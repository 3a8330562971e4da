// The `puppetry` subcommands: each registers its options and runs as a thin layer over the libraries.
#pragma once
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "motion/motion.h"
#include "motion/normalise.h"
#include "motion/roles.h"
#include "transfer/retarget.h"
#include "validate/subject.h"

namespace puppetry::validate {
struct ClipAnalysis;
}

namespace puppetry::app {

// Exit codes shared by every subcommand.
// kExitNoRender: view and render found no display or OpenGL here (not the input's fault).
constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitNoRender = 3;

// Registers a subcommand on `app`; the returned function runs it after parsing.
using Runner = std::function<int()>;
// Parses, runs the chosen subcommand and maps errors to exit codes: motion::Error (bad input) to
// 2 with its message, anything else to 1, a parse error as CLI11 reports it.
int run_cli(CLI::App& app, int argc, char** argv, const std::vector<std::pair<std::string, Runner>>& runners);
Runner add_info_command(CLI::App& app);
Runner add_convert_command(CLI::App& app);
Runner add_creature_command(CLI::App& app);
Runner add_gait_command(CLI::App& app);
Runner add_pairs_command(CLI::App& app);
Runner add_strip_command(CLI::App& app);
Runner add_model_command(CLI::App& app);
Runner add_validate_command(CLI::App& app);
Runner add_view_command(CLI::App& app);    // in `puppetry` only: they link the view
Runner add_render_command(CLI::App& app);
Runner add_synthesize_command(CLI::App& app);
Runner add_eval_synthesis_command(CLI::App& app);
Runner add_retarget_command(CLI::App& app);
Runner add_eval_retarget_command(CLI::App& app);
// eval-retarget's summary as Markdown tables, one per direction, and as a self-contained page.
std::string eval_table(const nlohmann::json& eval);
std::string eval_html(const nlohmann::json& eval);
// The autoencoder commands run in their own binary, puppetry-ae (libtorch takes a second to load):
// `puppetry` lists them in its help and hands their command lines over whole.
Runner add_train_ae_command(CLI::App& app);
Runner add_reconstruct_command(CLI::App& app);
Runner add_eval_ae_command(CLI::App& app);
Runner add_train_transfer_command(CLI::App& app);
// retarget --stream: source frames from a BVH stream ("-" for stdin) through a neural method.
struct StreamRequest {
  std::string input, target, output;
  transfer::RetargetOptions options;
};
int run_stream(const StreamRequest& request);
// Set by puppetry-ae, which links the networks; empty in puppetry (it hands --stream over).
extern std::function<int(const StreamRequest&)> g_stream_runner;
// Adds the neural methods (lst, fnn and the ablations) to transfer::retarget; puppetry-ae only.
void register_neural_methods();
void add_autoencoder_forwarders(CLI::App& app);
bool is_autoencoder_command(const std::string& name);
// Whether a command line needs puppetry-ae: an autoencoder command, or retarget and eval-retarget
// with a neural method.
bool needs_autoencoder_binary(int argc, char** argv);
// Replaces this process by puppetry-ae with the same arguments; returns only on failure (status 1).
int run_autoencoder_binary(int argc, char** argv);
// `name` in this binary's folder (from /proc/self/exe, else from `argv0`).
std::string sibling_binary(const std::string& name, const char* argv0 = "");

// Writes a stick-figure strip (SVG) of a canonical motion with its contact labels.
void write_strip(const std::string& path, const motion::Motion& motion, const motion::Roles& roles, const std::string& title,
                 int panels = 6);

// Loads a BVH file, or a built-in procedural gait ("builtin:dog-trot"; see builtin_help()).
motion::Motion load_input(const std::string& spec);
std::string builtin_help();
// The creature of a built-in input ("dog" for "builtin:dog-trot"); "" for a file.
std::string builtin_creature(const std::string& spec);

// The models folder of the neural methods: `given`, else $PUPPETRY_MODELS, else "models".
std::string models_dir(const std::string& given);

// --unit, --up and --floor, shared by the commands that normalise.
struct FrameOptions {
  std::string unit, up, floor = "detect";
  void add_to(CLI::App& command);
  motion::NormaliseOptions normalise_options() const;  // throws motion::Error on bad values
};

// An input in the canonical frame: a file normalised (unit and up from `frame`, else detected); a
// built-in gait as it is, since it is canonical already and detection can misjudge it (the
// hexapod's knees stand above its body, which reads as upside down).
// `report` (may be null) gets what normalising found (for a built-in: its floor at the file's zero).
motion::Motion load_canonical(const std::string& spec, const FrameOptions& frame, motion::NormaliseReport* report = nullptr);

// One validation: the clip's creature (or one derived from it) and, when given, its source.
struct ValidateRequest {
  std::string input, source, creature, source_creature, output, batch;
  FrameOptions frame;
  bool no_sim = false;
  bool no_sheet = false;  // no contact sheet in the report
  // Where plain tracking falls: "predictive" (sampled plans, the default), "search" (the
  // window search) or "plain" (no corrections).
  std::string controller = "predictive";
  bool search = false;      // --search: the controller "search"
  uint64_t search_seed = 1;
  bool batch_mode = false;  // clips in parallel: each correction on one thread, no progress lines
  bool input_canonical = false;  // the input is Puppetry's own output (meters, Y-up): read as it is
};
// The clip (or built-in) as validate reads it, with its body (its creature's, or derived from it);
// `report` gets how it was normalised. `as_source`: see validate::subject_of.
validate::Subject load_subject(const std::string& input, const std::string& creature, const FrameOptions& frame,
                               bool canonical, bool as_source, motion::NormaliseReport& report);
// Validates `input` and writes report.json and report.html into `out_dir` (in `puppetry` only).
validate::ClipAnalysis validate_clip(const ValidateRequest& request, const std::string& input, const std::string& out_dir);

// A validation as the other commands use it: its verdict and every metric's value and verdict.
struct ValidationOutcome {
  struct Entry {
    std::string id, verdict;  // verdict "n/a" when the metric does not apply
    double value = 0;         // NaN when it does not apply
  };
  std::string verdict;
  std::vector<Entry> metrics;
  double value(const std::string& id) const;  // NaN when absent or not applicable
};
// What retarget --validate and eval-retarget --sim run: validate_clip in `puppetry`; in
// `puppetry-ae`, which does not link MuJoCo, `puppetry validate` beside it as a child process.
using ValidateRunner = std::function<ValidationOutcome(const ValidateRequest&, const std::string& input, const std::string& out_dir)>;
extern ValidateRunner g_validate_runner;
ValidationOutcome validate_in_process(const ValidateRequest& request, const std::string& input, const std::string& out_dir);
ValidationOutcome validate_in_child(const ValidateRequest& request, const std::string& input, const std::string& out_dir);
// Runs args[0] (a path) with `args`, its stdout dropped, its stderr this process's; returns its exit
// status (127: it could not be run; -1: a signal ended it).
int run_child(std::vector<std::string> args);

}  // namespace puppetry::app
