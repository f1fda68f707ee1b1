// `lfd eval`: run a saved policy for N seeded episodes and summarize; with
// --video / --frames, also draw the first episodes (lfd_env_render).
#define LFD_EXPERIMENTAL_API  // lfd_env_render
#include <dirent.h>
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "handles.h"
#include "png.h"
#include "progress_printer.h"
#include "table.h"
#include "video.h"

namespace lfd::cli {

namespace {

// Steps of an episode without a horizon, as lfd_evaluate (lfd.h).
constexpr uint32_t kStepLimitWithoutHorizon = 10000;

struct Rendered {
  uint32_t episodes = 0;
  uint64_t frames = 0;
};

// True when dir holds a file named as --frames names them.
bool holds_frames(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr)
    throw Failure(LFD_E_IO, "cannot read --frames '" + dir + "': " + std::strerror(errno));
  bool found = false;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.rfind("frame_", 0) == 0 && name.size() > 4 &&
        name.compare(name.size() - 4, 4, ".png") == 0) {
      found = true;
      break;
    }
  }
  ::closedir(d);
  return found;
}

// Refuses what --video / --frames cannot do before any episode runs.
void check_render_options(const EvalOptions& o) {
  if (o.video_episodes == 0) throw UsageError("--video-episodes is 0; expected >= 1");
  if (o.video_episodes > o.episodes)
    throw UsageError(format("--video-episodes is %u but only %u episodes are evaluated",
                            o.video_episodes, o.episodes));
  if (o.width < 1 || o.width > LFD_RENDER_MAX_SIZE || o.height < 1 ||
      o.height > LFD_RENDER_MAX_SIZE)
    throw UsageError(format("--width %u --height %u: each must be 1..%d", o.width, o.height,
                            LFD_RENDER_MAX_SIZE));
  if (!(o.fps > 0.0 && o.fps <= 1000.0))
    throw UsageError(format("--fps %g: expected a rate in (0, 1000]", o.fps));
  if (!o.video.empty()) {
    check_can_write(o.video, o.force);
    if (find_on_path("ffmpeg").empty())
      throw Failure(LFD_E_UNSUPPORTED,
                    "--video needs ffmpeg on PATH (Debian: apt-get install ffmpeg); --frames "
                    "DIR writes PNG frames without it");
  }
  if (!o.frames.empty()) {
    struct stat st {};
    if (::stat(o.frames.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode))
        throw Failure(LFD_E_IO, "--frames '" + o.frames + "' exists and is not a directory");
      if (!o.force && holds_frames(o.frames))
        throw Failure(LFD_E_IO, "--frames '" + o.frames +
                                    "' already holds frames; pass --force to replace them");
    }
  }
}

// Makes the --frames directory if it does not exist yet.
void make_frames_dir(const std::string& dir) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0) return;
  if (::mkdir(dir.c_str(), 0777) != 0)
    throw Failure(LFD_E_IO, "cannot make --frames '" + dir + "': " + std::strerror(errno));
}

// Draws the first o.video_episodes episodes, as lfd_evaluate runs them.
Rendered render_episodes(const Policy& policy, Env& env, const EvalOptions& o) {
  const struct lfd_env_info ei = env_info(env.get());
  const uint32_t limit = ei.horizon ? ei.horizon : kStepLimitWithoutHorizon;
  const char* camera = o.camera.empty() ? nullptr : o.camera.c_str();
  std::unique_ptr<VideoWriter> video;
  if (!o.video.empty()) video = std::make_unique<VideoWriter>(o.video, o.width, o.height, o.fps);
  std::vector<uint8_t> rgb(size_t{o.width} * o.height * 3);
  std::vector<float> obs(ei.obs_dim), act(ei.act_dim);
  Rendered r;
  ProgressPrinter progress("render", "frames");
  auto frame = [&](uint32_t episode, uint32_t step) {
    check(lfd_env_render(env.get(), o.width, o.height, camera, rgb.data()));
    if (video) video->write(rgb.data());
    if (!o.frames.empty())
      write_file(o.frames + format("/frame_%03u_%05u.png", episode, step),
                 encode_png(o.width, o.height, rgb.data()));
    ++r.frames;
    lfd_progress p{};
    p.struct_size = sizeof p;
    p.done = r.frames;
    p.loss = p.value = NAN;
    if (ProgressPrinter::callback(&p, &progress) != 0)
      throw Failure(LFD_E_CANCELLED, "interrupted while rendering");
  };
  for (uint32_t ep = 0; ep < o.video_episodes; ++ep) {
    env.reset(o.seed + ep, obs.data());
    frame(ep, 0);
    for (uint32_t t = 0; t < limit;) {
      policy.act(obs.data(), act.data());
      float reward = 0.0f;
      const uint32_t flags = env.step(act.data(), obs.data(), &reward);
      frame(ep, ++t);
      if (flags) break;
    }
    ++r.episodes;
  }
  progress.finish();
  if (video) video->finish();
  return r;
}

}  // namespace

int run_eval(const EvalOptions& o) {
  const bool rendering = !o.video.empty() || !o.frames.empty();
  if (rendering) check_render_options(o);
  Policy policy = load_policy(o.policy);
  Env env = make_env(o.env);
  if (rendering) {
    // An env that cannot draw (or an unknown camera, no GL) fails here,
    // before the evaluation runs.
    std::vector<uint8_t> probe(size_t{o.width} * o.height * 3);
    check(lfd_env_render(env.get(), o.width, o.height, o.camera.empty() ? nullptr : o.camera.c_str(),
                         probe.data()));
    if (!o.frames.empty()) make_frames_dir(o.frames);
  }
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  {
    ProgressPrinter progress("eval");
    r = evaluate(policy.get(), env.get(), o.episodes, o.seed, &ProgressPrinter::callback,
                 &progress);
    progress.complete();
  }
  Rendered rendered;
  if (rendering) rendered = render_episodes(policy, env, o);
  const struct lfd_env_info ei = env_info(env.get());
  const struct lfd_policy_info pi = policy_info(policy.get());
  if (o.json) {
    nlohmann::json j = {{"policy", o.policy},
                        {"algorithm", pi.algorithm},
                        {"env", ei.name},
                        {"episodes", r.episodes},
                        {"seed", o.seed},
                        {"mean_return", r.mean_return},
                        {"std_return", r.std_return},
                        {"success_rate", r.success_rate},
                        {"mean_length", r.mean_length}};
    if (rendering)
      j["rendered"] = {{"episodes", rendered.episodes}, {"frames", rendered.frames},
                       {"width", o.width},      {"height", o.height},
                       {"video", o.video},      {"frames_dir", o.frames}};
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("policy    %s (%s)\n", o.policy.c_str(), pi.algorithm);
  std::printf("env       %s\n", ei.name);
  std::printf("episodes  %u (seeds %llu..%llu)\n", r.episodes,
              static_cast<unsigned long long>(o.seed),
              static_cast<unsigned long long>(o.seed + r.episodes - 1));
  std::printf("return    %s\n", mean_std(r.mean_return, r.std_return).c_str());
  std::printf("success   %s\n", percent(r.success_rate).c_str());
  std::printf("length    %.1f\n", r.mean_length);
  if (rendering) {
    // The drawn episodes replay the evaluation's first ones: name them by seed.
    const std::string seeds =
        rendered.episodes > 1
            ? format("seeds %llu..%llu", static_cast<unsigned long long>(o.seed),
                     static_cast<unsigned long long>(o.seed + rendered.episodes - 1))
            : format("seed %llu", static_cast<unsigned long long>(o.seed));
    const std::string what = format("%llu frames of %ux%u, %u episode%s (%s)",
                                    static_cast<unsigned long long>(rendered.frames), o.width,
                                    o.height, rendered.episodes, rendered.episodes > 1 ? "s" : "",
                                    seeds.c_str());
    if (!o.video.empty())
      std::printf("video     %s (%s, %g fps)\n", o.video.c_str(), what.c_str(), o.fps);
    if (!o.frames.empty())
      std::printf("frames    %s/frame_EEE_SSSSS.png (%s)\n", o.frames.c_str(), what.c_str());
  }
  return 0;
}

}  // namespace lfd::cli
