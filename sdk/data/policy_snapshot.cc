#include "data/policy_snapshot.h"

#include <cmath>
#include <set>

#include "core/error.h"
#include "data/checks.h"

namespace lfd {

const NetworkData* PolicySnapshot::find_network(const std::string& name) const {
  for (const auto& n : networks)
    if (n.name == name) return &n;
  return nullptr;
}

void PolicySnapshot::validate() const {
  const lfd_status F = LFD_E_FORMAT;
  if (format_version == 0 || format_version > kFormatVersion)
    fail(F, "policy format version %u is not supported (this lfd reads 1..%u)", format_version,
         kFormatVersion);
  check_text(algorithm, "policy algorithm", 1, kMaxNameBytes, F);
  if (obs_dim == 0 || obs_dim > kMaxDim)
    fail(F, "policy obs_dim is %u, expected 1..%u", obs_dim, kMaxDim);
  check_action_space(act_space, "policy", F);
  check_fields(fields, obs_dim, "policy", F);

  if (!obs_shift.empty() && obs_shift.size() != obs_dim)
    fail(F, "policy normalizer obs_shift has %zu values, expected %u or none", obs_shift.size(),
         obs_dim);
  if (!obs_scale.empty() && obs_scale.size() != obs_dim)
    fail(F, "policy normalizer obs_scale has %zu values, expected %u or none", obs_scale.size(),
         obs_dim);
  if (!all_finite(obs_shift.data(), obs_shift.size()) ||
      !all_finite(obs_scale.data(), obs_scale.size()))
    fail(F, "policy normalizer has a NaN or infinite value");
  if (!std::isfinite(obs_clip) || !(obs_clip > 0))
    fail(F, "policy normalizer obs_clip is %g, expected a finite value > 0",
         static_cast<double>(obs_clip));

  std::set<std::string> names;
  for (const auto& n : networks) {
    check_text(n.name, "policy network name", 1, kMaxNameBytes, F);
    if (!names.insert(n.name).second) fail(F, "policy has two networks named '%s'", n.name.c_str());
    n.validate("policy");
  }

  if (static_cast<uint8_t>(head) > static_cast<uint8_t>(HeadKind::kCategorical))
    fail(F, "policy head kind %u is unknown (expected 0..3)", static_cast<unsigned>(head));
  if (static_cast<uint8_t>(squash) > static_cast<uint8_t>(Squash::kTanh))
    fail(F, "policy squash %u is unknown (expected 0..1)", static_cast<unsigned>(squash));
  if (act_kind > LFD_ACT_PROCEDURE)
    fail(F, "policy act kind %u is unknown (expected 0..%d)", act_kind, LFD_ACT_PROCEDURE);

  const NetworkData* pi = find_network("pi");
  if (pi == nullptr) fail(F, "policy has no network named 'pi'");
  if (pi->input_dim() != obs_dim)
    fail(F, "policy network 'pi' takes %u inputs, expected obs_dim %u", pi->input_dim(), obs_dim);
  const uint32_t act_dim = act_space.dim;
  const bool categorical = head == HeadKind::kCategorical;
  if (categorical != act_space.is_discrete())
    fail(F, "policy head %s does not fit a %s action space",
         categorical ? "categorical" : "continuous", act_space.describe().c_str());
  uint32_t want_out = act_dim;
  const char* head_name = "deterministic";
  switch (head) {
    case HeadKind::kDeterministic:
      break;
    case HeadKind::kGaussian:
      head_name = "gaussian";
      break;
    case HeadKind::kGaussianStateStd:
      head_name = "gaussian_state_std";
      want_out = 2 * act_dim;
      break;
    case HeadKind::kCategorical:
      head_name = "categorical";
      want_out = act_space.n;
      break;
  }
  if (pi->output_dim() != want_out)
    fail(F, "policy network 'pi' gives %u outputs, a %s head over %s needs %u", pi->output_dim(),
         head_name, act_space.describe().c_str(), want_out);
  if (head == HeadKind::kGaussian) {
    if (log_std.size() != act_dim)
      fail(F, "policy log_std has %zu values, a gaussian head needs %u", log_std.size(), act_dim);
    if (!all_finite(log_std.data(), log_std.size()))
      fail(F, "policy log_std has a NaN or infinite value");
  } else if (!log_std.empty()) {
    fail(F, "policy log_std has %zu values, only a gaussian head has log_std", log_std.size());
  }
  if (squash == Squash::kTanh) {
    if (categorical) fail(F, "policy tanh squash does not apply to a categorical head");
    if (!act_space.bounded())
      fail(F, "policy tanh squash needs finite action bounds for all %u dimensions", act_dim);
  }

  if (act_kind == LFD_ACT_ARGMAX && !categorical)
    fail(F, "policy act kind argmax needs a categorical head, not %s", head_name);
  if (act_kind == LFD_ACT_MEAN && categorical)
    fail(F, "policy act kind mean does not apply to a categorical head (use argmax)");
  if (act_kind == LFD_ACT_PROCEDURE)
    check_text(procedure, "policy procedure name", 1, kMaxNameBytes, F);
  else
    check_text(procedure, "policy procedure name", 0, kMaxNameBytes, F);
  for (const auto& kv : procedure_params) {
    check_text(kv.first, "policy procedure parameter name", 1, kMaxKeyBytes, F);
    if (!std::isfinite(kv.second))
      fail(F, "policy procedure parameter '%s' is not finite", kv.first.c_str());
  }
  check_string_map(metadata, "policy metadata", F);
}

}  // namespace lfd
