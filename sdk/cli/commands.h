// The subcommands of `lfd`. main.cc parses the command line into these
// option structs; each run_* returns the process exit status and reports
// failures by throwing Failure or UsageError (see handles.h).
#ifndef LFD_SDK_CLI_COMMANDS_H_
#define LFD_SDK_CLI_COMMANDS_H_

#include <cstdint>
#include <string>
#include <vector>

namespace lfd::cli {

struct QuickstartOptions {
  std::string env = "builtin:mountain_car?actions=continuous";
  uint64_t seed = 0;
  uint32_t episodes = 3;        // expert-level demonstrations; levels 1 and 2 get 5x and 10x
  uint32_t eval_episodes = 50;  // episodes for each evaluated row
  float noise_good = 0.2f;      // level 0: the expert with this action noise
  float eps1 = 0.85f, eps2 = 0.95f;  // levels 1, 2: uniform random actions with this probability
  uint64_t steps = 0;           // gradient steps of each learner; 0 = the quickstart's own
  std::string out;              // directory to keep demos and policy, or ""
  bool force = false;
};
int run_quickstart(const QuickstartOptions& options);

struct RecordOptions {
  std::string env;
  uint32_t episodes = 10;
  float noise = 0.0f;
  int32_t level = 0;
  uint64_t seed = 0;
  bool only_successful = false;
  uint32_t max_attempts = 0;
  std::string policy;  // .lfdp to roll out instead of the scripted expert
  std::string out;
  bool force = false;
  bool append = false;
};
int run_record(const RecordOptions& options);

struct TrainOptions {
  std::string algo = "bc";
  std::vector<std::string> demos;
  std::vector<std::string> config;
  uint64_t steps = 0;
  std::string env;
  uint32_t eval_episodes = 20;
  uint64_t eval_seed = 1000000;
  std::string out;
  std::string checkpoint;
  uint64_t checkpoint_every = 0;  // units between checkpoint saves (0 = only at the end)
  std::string resume;
  bool force = false;
  bool mpi = false;  // one rank of a job under mpirun (liblfd_mpi, docs/scaleout.md)
};
int run_train(const TrainOptions& options);

struct EvalOptions {
  std::string policy;
  std::string env;
  uint32_t episodes = 20;
  uint64_t seed = 1000000;
  bool json = false;
  // Rendering (lfd_env_render): the first video_episodes episodes of the
  // evaluation (the same seeds, so the same deterministic rollouts) drawn
  // after the reset and after every step, into a video (ffmpeg) and/or PNG
  // frames DIR/frame_<episode>_<step>.png.
  std::string video;
  std::string frames;
  uint32_t video_episodes = 1;
  uint32_t width = 480, height = 480;
  double fps = 30.0;
  std::string camera;  // "" = the env's default view
  bool force = false;  // replace the video file / frames in an existing DIR
};
int run_eval(const EvalOptions& options);

struct InfoOptions {
  std::string file;
  bool json = false;
};
int run_info(const InfoOptions& options);

// `lfd demos generate`: one dataset with several quality levels (level i is
// the i-th spec of `levels`, 0 = best); docs/demos.md has the level grammar.
struct GenerateOptions {
  std::string env;
  std::vector<std::string> levels;       // e.g. "expert", "expert+noise=0.3", "random"
  std::vector<uint32_t> episodes = {10};  // one count for all levels, or one per level
  std::vector<uint64_t> transitions;      // instead of episodes: steps per level (one or per level)
  uint64_t seed = 0;
  bool only_successful = false;          // keep only successful episodes (every level)
  uint32_t max_attempts = 0;             // per level, with only_successful (0 = 100 x episodes)
  std::string experts_dir;               // "" = default_experts_dir()
  std::string out;
  bool force = false;
};
int run_generate(const GenerateOptions& options);

// `lfd demos stats FILE`: episodes, return and success per quality level,
// and how each level was made (the dataset's metadata).
struct StatsOptions {
  std::string file;
  bool json = false;
};
int run_stats(const StatsOptions& options);

// `lfd demos boost D --policy P --env E --by length -o D2`: IRPO's boosting
// operator on its own (lfd_dataset_boost; docs/learners/irpo.md).
struct BoostCliOptions {
  std::string file, policy, env, by = "length", scope = "key", out;
  uint32_t episodes = 0;
  uint64_t seed = 0;
  double cell = 0.05;
  bool force = false;
};
int run_boost(const BoostCliOptions& options);

// `lfd demos import IN... -o OUT.lfdd` and `lfd demos export IN.lfdd --format
// F -o OUT`: other ecosystems' files (lfd_dataset_import / _export,
// liblfd_interop; docs/interop.md).
struct DemosImportOptions {
  std::vector<std::string> inputs;
  std::string out, format = "auto", levels_from_mask, obs_keys;
  int32_t level = 0;
  bool force = false;
};
int run_demos_import(const DemosImportOptions& options);
struct DemosExportOptions {
  std::string file, format, out;
  bool force = false;
};
int run_demos_export(const DemosExportOptions& options);
// The LFD_FORMAT_* of a name ("auto", "minari", "d4rl", "robomimic", "npz", "csv").
uint32_t format_code(const std::string& name);

// `lfd expert train --env E`: PPO on the dense reward with the task's preset
// (docs/experts.md), evaluated and saved as the task's expert snapshot.
struct ExpertTrainOptions {
  std::string env;
  std::vector<std::string> config;       // key=value over the preset
  uint64_t steps = 0;                    // 0 = the preset's
  uint64_t seed = 0;
  std::vector<uint64_t> keep_at;         // also save snapshots at these env steps
  std::string curve;                     // learning-curve CSV ("" = none)
  uint32_t eval_episodes = 20;
  std::string out;                       // "" = the experts dir's file for the task
  bool force = false;
};
int run_expert_train(const ExpertTrainOptions& options);
// `lfd expert list`: every task, its expert (snapshot file or scripted) and
// the snapshot's recorded return.
int run_expert_list(const std::string& experts_dir);

// `lfd plot`: learning curves (CSV written by the online learners) as SVG.
// Files whose names differ only in a seed part ("_seed3", "-s3") are one
// group, drawn as their mean with a band (min..max over the group).
struct PlotOptions {
  std::vector<std::string> files;
  std::string out;
  std::string x = "steps";               // column on the x axis
  std::vector<std::string> y = {"eval_return"};  // one panel per column
  std::string title;
  bool force = false;
};
int run_plot(const PlotOptions& options);

// `lfd export POLICY --onnx OUT`: the policy as an ONNX model
// (lfd_policy_export_onnx; docs/onnx.md).
struct ExportOptions {
  std::string policy;
  std::string onnx;
  bool force = false;
};
int run_export(const ExportOptions& options);

// verbose: also each task's variants, fields and options (lfd_env_describe); json: every
// task as a JSON array instead of the table.
int run_envs(bool verbose, bool json);
int run_version();

// Refuses to replace an existing file unless force is set.
void check_can_write(const std::string& path, bool force);

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_COMMANDS_H_
