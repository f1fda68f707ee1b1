#include "learners/offline_actor_data.h"

#include <algorithm>

#include "core/error.h"
#include "learners/snapshot_metadata.h"

namespace lfd {
namespace {

constexpr double kObsClip = 100.0;

}  // namespace

OfflineActorData make_offline_actor_data(const std::vector<Dataset>& demos,
                                         const std::vector<int32_t>& stats_levels,
                                         const std::string& owner) {
  if (demos.empty())
    fail(LFD_E_STATE, "%s has no demonstrations; call lfd_learner_add_demonstrations first",
         owner.c_str());
  OfflineActorData d;
  d.obs_dim = demos.front().obs_dim();
  d.act_space = demos.front().action_space();
  for (const Dataset& ds : demos)
    if (d.act_space.low.empty() && !ds.action_space().low.empty()) d.act_space = ds.action_space();
  if (d.act_space.is_discrete() || !d.act_space.bounded())
    fail(LFD_E_CONFIG,
         "%s needs box actions with finite bounds; the demonstrations hold %s%s (record them "
         "with lfd_record or give the bounds with lfd_dataset_set_action_bounds)",
         owner.c_str(), d.act_space.describe().c_str(),
         d.act_space.is_discrete() ? "" : " without bounds");
  d.act_dim = d.act_space.dim;
  d.data = Transitions::from(demos);
  if (d.data.size() == 0)
    fail(LFD_E_STATE, "%s: the demonstrations hold no transition", owner.c_str());
  // Observations standardized (shift -mean, scale 1 / std, as the authors'
  // codes do) over the chosen levels.
  d.norm = RunningNormalizer(d.obs_dim, kObsClip, 1e-6);
  std::vector<float> rows;
  size_t n = 0;
  for (size_t c = 0; c < d.data.size(); ++c) {
    if (!stats_levels.empty() &&
        std::find(stats_levels.begin(), stats_levels.end(), d.data.level[c]) == stats_levels.end())
      continue;
    const float* x = d.data.obs.col(static_cast<Eigen::Index>(c)).data();
    rows.insert(rows.end(), x, x + d.obs_dim);
    ++n;
  }
  if (n == 0) fail(LFD_E_STATE, "%s: no transition has one of the selected levels", owner.c_str());
  d.norm.update(rows.data(), n);
  for (Eigen::Index c = 0; c < d.data.obs.cols(); ++c) {
    d.norm.apply(d.data.obs.col(c).data(), d.data.obs.col(c).data());
    d.norm.apply(d.data.next_obs.col(c).data(), d.data.next_obs.col(c).data());
  }
  rl::actions_to_unit(d.act_space.low, d.act_space.high, &d.data.act);
  d.data.act = d.data.act.cwiseMax(-1.0f).cwiseMin(1.0f);
  return d;
}

PolicySnapshot offline_actor_snapshot(const std::string& algorithm, const OfflineActorData& d,
                                      const rl::SquashedGaussianActor& actor,
                                      const Config& resolved, const std::vector<Dataset>& demos,
                                      uint64_t steps) {
  PolicySnapshot s;
  s.algorithm = algorithm;
  s.obs_dim = d.obs_dim;
  s.act_space = d.act_space;
  s.fields = demos.front().fields();
  s.obs_shift = d.norm.shift();
  s.obs_scale = d.norm.scale();
  s.obs_clip = static_cast<float>(d.norm.clip());
  s.networks.push_back(actor.net().to_data("pi"));
  s.head = HeadKind::kGaussianStateStd;
  s.squash = Squash::kTanh;
  s.act_kind = LFD_ACT_MEAN;
  set_common_metadata(resolved, &s);
  set_demos_metadata(demos, &s);
  s.metadata["train_steps"] = std::to_string(steps);
  return s;
}

}  // namespace lfd
