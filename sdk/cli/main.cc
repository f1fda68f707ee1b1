// `lfd`: the command-line host of liblfd. It uses only the public C API;
// this file maps the command line onto the run_* functions of commands.h.
//
// Exit status: 0 success, 1 an lfd call failed ("lfd: error: LFD_E_...:
// message" on stderr), 2 the command line is wrong.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "handles.h"
#include "progress_printer.h"
#include "table.h"

namespace lfd::cli {
namespace {

// A whole number of at least `min`, refused with a readable range (CLI11's
// PositiveNumber prints its upper bound, DBL_MAX, in 309 digits).
CLI::Validator whole_at_least(long long min) {
  return CLI::Validator(
      [min](std::string& value) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(value.c_str(), &end, 10);
        if (value.empty() || end != value.c_str() + value.size() || errno != 0 || v < min)
          return "'" + value + "' is not a whole number >= " + std::to_string(min);
        return std::string();
      },
      "INT>=" + std::to_string(min));
}

// A finite number above `min` (strict) or at least `min`, refused readably.
CLI::Validator number_from(double min, bool strict) {
  const std::string what = std::string(strict ? "above " : ">= ") + CLI::detail::to_string(min);
  return CLI::Validator(
      [min, strict, what](std::string& value) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(v) ||
            (strict ? !(v > min) : !(v >= min)))
          return "'" + value + "' is not a number " + what;
        return std::string();
      },
      "NUMBER" + std::string(strict ? ">" : ">=") + CLI::detail::to_string(min));
}

constexpr const char* kSpecHelp =
    "environment spec, e.g. builtin:point_reach or "
    "'builtin:mountain_car?actions=continuous' (see lfd envs)";

// Refuses a library older than, or incompatible with, the header this binary
// was compiled against.
void check_library_version() {
  const uint32_t v = lfd_version();
  if (v / 1000000 != LFD_VERSION_MAJOR || v < LFD_VERSION_NUMBER) {
    throw Failure(LFD_E_UNSUPPORTED,
                  format("liblfd %u.%u.%u is loaded but this lfd needs %d.x.y, at least %d.%d.%d",
                         v / 1000000, (v / 1000) % 1000, v % 1000, LFD_VERSION_MAJOR,
                         LFD_VERSION_MAJOR, LFD_VERSION_MINOR, LFD_VERSION_PATCH));
  }
}

void print_log(int32_t level, const char* message, void*) {
  static const char* const kNames[] = {"error", "warning", "info", "debug"};
  std::fprintf(stderr, "lfd: %s: %s\n", level >= 0 && level <= 3 ? kNames[level] : "log", message);
}

// The registered learners, for the help text ("?" if the list is unavailable).
std::string learner_names() {
  try {
    std::string names;
    for (const std::string& n : lfd::cpp::algorithms()) names += (names.empty() ? "" : ",") + n;
    return names;
  } catch (const Failure&) {
    return "?";
  }
}

int run(int argc, char** argv) {
  CLI::App app{"lfd: learn control policies from imperfect demonstrations.", "lfd"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] {
    const uint32_t v = lfd_version();
    return format("lfd %d.%d.%d (liblfd %u.%u.%u)", LFD_VERSION_MAJOR, LFD_VERSION_MINOR,
                  LFD_VERSION_PATCH, v / 1000000, (v / 1000) % 1000, v % 1000);
  });
  app.footer("Run 'lfd COMMAND --help' for the options of a command.");
  int verbosity = 0;
  app.add_flag("-v,--verbose", verbosity, "print lfd's log messages on stderr (-vv: debug too)");

  QuickstartOptions qs;
  CLI::App* quickstart = app.add_subcommand(
      "quickstart",
      "Record demonstrations of a built-in task at three quality levels, train SPRINQL and "
      "behavior cloning (all levels, the best level, weighted) on them and compare the "
      "policies with the demonstrators (no files needed)");
  quickstart->add_option("--env", qs.env, kSpecHelp)->capture_default_str();
  quickstart->add_option("--seed", qs.seed, "seed of recording and evaluation")
      ->capture_default_str();
  quickstart
      ->add_option("--episodes", qs.episodes,
                   "expert-level demonstrations (levels 1 and 2 get 5x and 10x as many)")
      ->capture_default_str()
      ->check(whole_at_least(1));
  quickstart
      ->add_option("--eval-episodes", qs.eval_episodes,
                   "episodes for the expert and the learned policy")
      ->capture_default_str()
      ->check(whole_at_least(1));
  quickstart->add_option("--noise", qs.noise_good, "expert noise of quality level 0")
      ->capture_default_str()
      ->check(number_from(0, false));
  quickstart
      ->add_option("--eps1", qs.eps1, "probability of a random action per step, quality level 1")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  quickstart
      ->add_option("--eps2", qs.eps2, "probability of a random action per step, quality level 2")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  quickstart
      ->add_option("--steps", qs.steps,
                   "gradient steps of each learner (0 = 3000 for sprinql, bc's own default)")
      ->capture_default_str();
  quickstart->add_option("--out", qs.out,
                         "directory to save demos.lfdd and policy.lfdp in (default: save nothing)");
  quickstart->add_flag("--force", qs.force, "overwrite files in --out");

  CLI::App* demos = app.add_subcommand("demos", "Demonstration datasets (.lfdd)");
  demos->require_subcommand(1);
  RecordOptions rec;
  CLI::App* record = demos->add_subcommand(
      "record", "Record demonstrations with an env's scripted expert (or a policy) plus noise");
  record->add_option("--env", rec.env, kSpecHelp)->required();
  record
      ->add_option("--episodes", rec.episodes, "episodes to record (kept, with --only-successful)")
      ->capture_default_str()
      ->check(whole_at_least(1));
  record
      ->add_option("--noise", rec.noise,
                   "box: Gaussian noise std as a fraction of half the action range; "
                   "discrete: probability of a random action")
      ->capture_default_str()
      ->check(number_from(0, false));
  record
      ->add_option("--level", rec.level,
                   "quality level stored with the episodes (0 = best, -1 = unknown)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 1000));
  record->add_option("--seed", rec.seed, "episode i is reset with seed + i")->capture_default_str();
  record->add_flag("--only-successful", rec.only_successful, "keep only successful episodes");
  record
      ->add_option("--max-attempts", rec.max_attempts,
                   "with --only-successful, give up after this many episodes "
                   "(0 = 100 x episodes)")
      ->capture_default_str();
  record->add_option("--policy", rec.policy, "roll out this policy (.lfdp) instead of the expert")
      ->check(CLI::ExistingFile);
  record->add_option("-o,--out", rec.out, "output dataset (.lfdd)")->required();
  record->add_flag("--force", rec.force, "overwrite the output if it exists");
  record->add_flag("--append", rec.append, "add the episodes to the output if it exists");

  GenerateOptions gen;
  CLI::App* generate = demos->add_subcommand(
      "generate",
      "Generate one dataset of graded quality: level i from the i-th --levels spec (0 = best)");
  generate->add_option("--env", gen.env, kSpecHelp)->required();
  generate
      ->add_option("--levels", gen.levels,
                   "level sources, best first, e.g. expert,expert+noise=0.3,expert+eps=0.5,random "
                   "(docs/demos.md)")
      ->required()
      ->delimiter(',');
  generate
      ->add_option("--episodes", gen.episodes,
                   "episodes per level: one count for all, or one per level")
      ->delimiter(',')
      ->capture_default_str();
  generate
      ->add_option("--transitions", gen.transitions,
                   "instead of --episodes: steps per level (one count for all, or one per level); "
                   "whole episodes are recorded until the count, the last one cut there")
      ->delimiter(',');
  generate->add_option("--seed", gen.seed, "seed of the first episode")->capture_default_str();
  generate->add_flag("--only-successful", gen.only_successful,
                     "keep only successful episodes in every level");
  generate
      ->add_option("--max-attempts", gen.max_attempts,
                   "with --only-successful, episodes tried per level before giving up "
                   "(0 = 100 x episodes)")
      ->capture_default_str();
  generate->add_option("--experts", gen.experts_dir,
                       "folder of expert snapshots (default: $LFD_EXPERTS_DIR or lfd's experts/)");
  generate->add_option("-o,--out", gen.out, "output dataset (.lfdd)")->required();
  generate->add_flag("--force", gen.force, "overwrite the output if it exists");

  StatsOptions st;
  CLI::App* stats =
      demos->add_subcommand("stats", "Return and success per quality level of a dataset");
  stats->add_option("file", st.file, "dataset (.lfdd)")->required()->check(CLI::ExistingFile);
  stats->add_flag("--json", st.json, "print the statistics as JSON");

  BoostCliOptions bo;
  CLI::App* boost = demos->add_subcommand(
      "boost", "Let a policy's rollouts replace worse demonstrations (IRPO's boosting)");
  boost->add_option("file", bo.file, "dataset (.lfdd)")->required()->check(CLI::ExistingFile);
  boost->add_option("--policy", bo.policy, "policy whose rollouts compete (.lfdp)")
      ->required()
      ->check(CLI::ExistingFile);
  boost->add_option("--env", bo.env, kSpecHelp)->required();
  boost->add_option("--by", bo.by, "indicator f: length (success, then shorter), return, "
                    "smoothness or none (every rollout replaces)")
      ->capture_default_str()
      ->check(CLI::IsMember({"length", "return", "smoothness", "none"}));
  boost->add_option("--scope", bo.scope, "key: compete with the demonstrations of the same "
                    "goal or start; global: with the worst of all")
      ->capture_default_str()
      ->check(CLI::IsMember({"key", "global"}));
  boost->add_option("--episodes", bo.episodes, "rollouts (0 = as many as the dataset holds)")
      ->capture_default_str();
  boost->add_option("--seed", bo.seed, "reset seed of the first rollout")->capture_default_str();
  boost->add_option("--cell", bo.cell, "key grid in observation units")
      ->capture_default_str()
      ->check(number_from(0, true));
  boost->add_option("-o,--out", bo.out, "output dataset (.lfdd)")->required();
  boost->add_flag("--force", bo.force, "overwrite the output if it exists");

  DemosImportOptions im;
  CLI::App* import = demos->add_subcommand(
      "import", "Read Minari, D4RL, robomimic, NPZ or CSV demonstrations into an .lfdd "
      "(several files: level i for the i-th; docs/interop.md)");
  import->add_option("inputs", im.inputs, "input files (a Minari dataset is a directory)")
      ->required()
      ->check(CLI::ExistingPath);
  import->add_option("-o,--out", im.out, "output dataset (.lfdd)")->required();
  import->add_option("--format", im.format, "input format (auto: from each path)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "minari", "d4rl", "robomimic", "npz", "csv"}));
  import->add_option("--levels-from-mask", im.levels_from_mask,
                     "robomimic: masks whose demos get levels 0, 1, ... (e.g. better,okay,worse); "
                     "demos in none are left out");
  import->add_option("--obs-keys", im.obs_keys,
                     "robomimic and Minari dict observations: keys to join, in order (default: "
                     "every key, sorted)");
  import->add_option("--level", im.level, "quality level of a single file's episodes when it "
                     "does not rank them (-1 unknown)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 1000));
  import->add_flag("--force", im.force, "overwrite the output if it exists");

  DemosExportOptions dx;
  CLI::App* demos_export = demos->add_subcommand(
      "export", "Write an .lfdd as Minari, D4RL, NPZ or CSV (docs/interop.md)");
  demos_export->add_option("file", dx.file, "dataset (.lfdd)")
      ->required()
      ->check(CLI::ExistingFile);
  demos_export->add_option("--format", dx.format, "output format")
      ->required()
      ->check(CLI::IsMember({"minari", "d4rl", "npz", "csv"}));
  demos_export->add_option("-o,--out", dx.out, "output file (Minari: a new directory)")
      ->required();
  demos_export->add_flag("--force", dx.force, "overwrite an output file if it exists");

  CLI::App* expert = app.add_subcommand("expert", "Expert demonstrators (PPO snapshots)");
  expert->require_subcommand(1);
  ExpertTrainOptions et;
  CLI::App* expert_train = expert->add_subcommand(
      "train", "Train a PPO expert on a task's dense reward with its preset and save it");
  expert_train->add_option("--env", et.env, kSpecHelp)->required();
  expert_train->add_option("--config", et.config, "PPO setting key=value over the preset");
  expert_train->add_option("--steps", et.steps, "env steps (0 = the preset's)")
      ->capture_default_str();
  expert_train->add_option("--seed", et.seed, "training seed")->capture_default_str();
  expert_train
      ->add_option("--keep-at", et.keep_at,
                   "also save the policy at these env steps (earlier checkpoints, for "
                   "weaker demonstrators)")
      ->delimiter(',');
  expert_train->add_option("--curve", et.curve, "write the learning curve (CSV) here");
  expert_train->add_option("--eval-episodes", et.eval_episodes, "episodes of the final evaluation")
      ->capture_default_str()
      ->check(whole_at_least(1));
  expert_train->add_option("-o,--out", et.out,
                           "output policy (default: the experts folder's file for the task)");
  expert_train->add_flag("--force", et.force, "overwrite existing output files");
  std::string expert_list_dir;
  CLI::App* expert_list =
      expert->add_subcommand("list", "Every task's expert: snapshot file or scripted controller");
  expert_list->add_option("--experts", expert_list_dir,
                          "folder of expert snapshots (default: $LFD_EXPERTS_DIR or lfd's "
                          "experts/)");

  PlotOptions pl;
  CLI::App* plot = app.add_subcommand(
      "plot", "Draw learning curves (CSV from online learners) as SVG; seeds of a run are "
              "averaged with a min-max band");
  plot->add_option("files", pl.files, "curve files (.csv)")->required()->check(CLI::ExistingFile);
  plot->add_option("-o,--out", pl.out, "output image (.svg)")->required();
  plot->add_option("--x", pl.x, "column on the x axis")->capture_default_str();
  plot->add_option("--y", pl.y, "column(s) to plot, one panel each")
      ->delimiter(',')
      ->capture_default_str();
  plot->add_option("--title", pl.title, "title above the plot");
  plot->add_flag("--force", pl.force, "overwrite the output if it exists");

  TrainOptions tr;
  CLI::App* train =
      app.add_subcommand("train", "Train a learner on demonstrations and save the policy");
  train->add_option("--algo", tr.algo, "learner: " + learner_names() + " (see docs/learners/)")
      ->capture_default_str();
  train->add_option("--demos", tr.demos, "demonstration file(s) (.lfdd); repeat or list several")
      ->check(CLI::ExistingFile);
  train->add_option("--config", tr.config, "learner setting key=value; repeat for several");
  train
      ->add_option("--steps", tr.steps,
                   "training budget: gradient steps offline, env steps online; sets the "
                   "learner's `steps` key, so every schedule ends with it (0 = the learner's "
                   "default)")
      ->capture_default_str()
      ->check(whole_at_least(0));
  train->add_option("--env", tr.env,
                    std::string(kSpecHelp) +
                        "; online learners train in it, and the policy is "
                        "evaluated in it after training");
  train->add_option("--eval-episodes", tr.eval_episodes, "episodes of that evaluation (0 = none)")
      ->capture_default_str();
  train->add_option("--eval-seed", tr.eval_seed, "first seed of that evaluation")
      ->capture_default_str();
  train->add_option("-o,--out", tr.out, "output policy (.lfdp)")->required();
  train->add_option("--checkpoint", tr.checkpoint,
                    "also save the learner state (.lfdc) here: at the end, on Ctrl-C (which "
                    "stops at the next resume point) and with --checkpoint-every");
  train
      ->add_option("--checkpoint-every", tr.checkpoint_every,
                   "also save the checkpoint at the first resume point after every N steps "
                   "(0 = not periodically)")
      ->capture_default_str()
      ->check(whole_at_least(0));
  train->add_option("--resume", tr.resume, "continue from a checkpoint (.lfdc)")
      ->check(CLI::ExistingFile);
  train->add_flag("--force", tr.force, "overwrite existing output files");
  train->add_flag("--mpi", tr.mpi,
                  "one rank of a data-parallel job: run under mpirun -np N (needs liblfd_mpi; "
                  "rank 0 prints and saves the policy, rank r > 0 checkpoints to FILE.rankR)");

  EvalOptions ev;
  CLI::App* eval = app.add_subcommand("eval", "Evaluate a policy in an environment");
  eval->add_option("--policy", ev.policy, "policy file (.lfdp)")->required();
  eval->add_option("--env", ev.env, kSpecHelp)->required();
  eval->add_option("--episodes", ev.episodes, "episodes to run")
      ->capture_default_str()
      ->check(whole_at_least(1));
  eval->add_option("--seed", ev.seed, "episode i is reset with seed + i")->capture_default_str();
  eval->add_flag("--json", ev.json, "print the result as JSON");
  eval->add_option("--video", ev.video,
                   "also draw the first episode(s) into this video (ffmpeg; .mp4, .webm, .gif, "
                   "...)");
  eval->add_option("--frames", ev.frames,
                   "also draw them as PNG files DIR/frame_<episode>_<step>.png");
  eval->add_option("--video-episodes", ev.video_episodes,
                   "episodes drawn (the evaluation's first ones)")
      ->capture_default_str();
  eval->add_option("--width", ev.width, "frame width in pixels")->capture_default_str();
  eval->add_option("--height", ev.height, "frame height in pixels")->capture_default_str();
  eval->add_option("--fps", ev.fps, "frames per second of the video")->capture_default_str();
  eval->add_option("--camera", ev.camera,
                   "camera to draw from (a camera of the model, or 'free'); default: the "
                   "env's own view");
  eval->add_flag("--force", ev.force, "replace the video file or the frames in DIR");

  InfoOptions in;
  CLI::App* info = app.add_subcommand("info", "Summarize a dataset (.lfdd) or policy (.lfdp)");
  info->add_option("file", in.file, "file to describe")->required();
  info->add_flag("--json", in.json, "print the summary as JSON");

  ExportOptions ex;
  CLI::App* export_cmd = app.add_subcommand(
      "export",
      "Convert a policy for other runtimes: --onnx writes an ONNX model (opset 13) from raw "
      "observations 'obs' [N, obs_dim] to the actions lfd would choose, 'action' [N, act_dim], "
      "with the normalizer, squash, clip or argmax inside; policies that act by a procedure "
      "(VINS's shooting) are refused (docs/onnx.md)");
  export_cmd->add_option("policy", ex.policy, "policy file (.lfdp)")
      ->required()
      ->check(CLI::ExistingFile);
  export_cmd->add_option("--onnx", ex.onnx, "output ONNX model (.onnx)")->required();
  export_cmd->add_flag("--force", ex.force, "overwrite the output if it exists");

  CLI::App* envs = app.add_subcommand(
      "envs", "List every environment (built-in and adapter tasks) with dims and variants");
  bool envs_verbose = false, envs_json = false;
  envs->add_flag("-v,--verbose", envs_verbose,
                 "the long form: also each task's variants, fields and every option");
  envs->add_flag("--json", envs_json, "print every task as JSON (all fields)");
  CLI::App* version = app.add_subcommand("version", "Print the versions of lfd and liblfd");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0 to CLI11.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "lfd: error: %s\nRun with --help for more information.\n", e.what());
    return 2;
  }

  check_library_version();
  install_interrupt_handler();
  if (verbosity > 0) {
    check(lfd_set_log_callback(&print_log, verbosity > 1 ? LFD_LOG_DEBUG : LFD_LOG_INFO, nullptr));
  }
  if (*quickstart) return run_quickstart(qs);
  if (*record) return run_record(rec);
  if (*generate) return run_generate(gen);
  if (*stats) return run_stats(st);
  if (*boost) return run_boost(bo);
  if (*import) return run_demos_import(im);
  if (*demos_export) return run_demos_export(dx);
  if (*expert_train) return run_expert_train(et);
  if (*expert_list) return run_expert_list(expert_list_dir);
  if (*plot) return run_plot(pl);
  if (*train) return run_train(tr);
  if (*eval) return run_eval(ev);
  if (*info) return run_info(in);
  if (*export_cmd) return run_export(ex);
  if (*envs) return run_envs(envs_verbose, envs_json);
  if (*version) return run_version();
  return 2;
}

}  // namespace
}  // namespace lfd::cli

int main(int argc, char** argv) {
  try {
    return lfd::cli::run(argc, argv);
  } catch (const lfd::cli::Failure& e) {
    if (e.status() == LFD_E_CANCELLED && lfd::cli::interrupted() > 0) {
      std::fprintf(stderr, "lfd: interrupted: %s\n", e.what());
      return lfd::cli::kExitInterrupted;
    }
    std::fprintf(stderr, "lfd: error: %s: %s\n", lfd_status_name(e.status()), e.what());
    return 1;
  } catch (const lfd::cli::UsageError& e) {
    std::fprintf(stderr, "lfd: error: %s\nRun with --help for more information.\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lfd: error: %s\n", e.what());
    return 1;
  }
}
