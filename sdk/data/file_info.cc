#include "data/file_info.h"

#include "core/error.h"
#include "data/atomic_file.h"
#include "data/checkpoint_io.h"
#include "data/dataset_io.h"
#include "data/envelope.h"
#include "data/policy_io.h"

namespace lfd {
namespace {

std::string clip_text(const std::string& s, size_t max) {
  std::string out;
  for (char c : s) out += (c == '\n' || c == '\t') ? ' ' : c;
  if (out.size() > max) {
    // Cut on a UTF-8 boundary.
    size_t n = max;
    while (n > 0 && (static_cast<unsigned char>(out[n]) & 0xC0) == 0x80) --n;
    out = out.substr(0, n) + "...";
  }
  return out;
}

// " bounds [l, h] ..." (the first 8), or " unbounded".
std::string describe_bounds(const std::vector<float>& low, const std::vector<float>& high) {
  if (low.empty() || low.size() != high.size()) return " unbounded";
  std::string out = " bounds";
  for (size_t i = 0; i < low.size() && i < 8; ++i)
    out += strformat(" [%g, %g]", static_cast<double>(low[i]), static_cast<double>(high[i]));
  if (low.size() > 8) out += " ...";
  return out;
}

std::string describe_space(const ActionSpace& s) {
  std::string out = s.describe();
  if (!s.is_discrete()) out += describe_bounds(s.low, s.high);
  return out;
}

std::string describe_fields(const std::vector<ObsField>& fields) {
  if (fields.empty()) return "none";
  std::string out;
  for (const auto& f : fields)
    out += strformat("%s%s[%u..%u)", out.empty() ? "" : ", ", f.name.c_str(), f.offset,
                     f.offset + f.size);
  return out;
}

std::string describe_map(const std::map<std::string, std::string>& m, const char* indent) {
  std::string out;
  for (const auto& kv : m)
    out += strformat("%s%s = %s\n", indent, kv.first.c_str(), clip_text(kv.second, 100).c_str());
  return out;
}

std::string describe_networks(const std::vector<NetworkData>& nets) {
  static const char* kAct[] = {"identity", "tanh", "relu"};
  std::string out;
  for (const auto& n : nets) {
    out += strformat("    %s: %u", n.name.c_str(), n.input_dim());
    for (const auto& l : n.layers) {
      const unsigned a = static_cast<unsigned>(l.activation);
      out += strformat(" -> %u %s%s", l.out, a < 3 ? kAct[a] : "?", l.layer_norm ? "+ln" : "");
    }
    out += strformat("  (%llu parameters)\n", static_cast<unsigned long long>(n.num_parameters()));
  }
  return out;
}

std::string header_line(const EnvelopeHeader& h, uint64_t bytes) {
  return strformat("%s file (%s), format version %u, %llu bytes\n", kind_name(h.kind),
                   h.kind.c_str(), h.format_version, static_cast<unsigned long long>(bytes));
}

}  // namespace

std::string describe_dataset(const Dataset& ds) {
  std::string out;
  out += strformat("  observations: %u values%s; fields: %s\n", ds.obs_dim(),
                   ds.obs_low().empty() ? "" : describe_bounds(ds.obs_low(), ds.obs_high()).c_str(),
                   describe_fields(ds.fields()).c_str());
  out += strformat("  actions: %s\n", describe_space(ds.action_space()).c_str());
  if (!ds.env().empty()) out += strformat("  env: %s\n", clip_text(ds.env(), 200).c_str());
  if (!ds.metadata().empty()) out += "  metadata:\n" + describe_map(ds.metadata(), "    ");
  out += strformat("  episodes: %zu, steps: %llu, digest %s\n", ds.episodes().size(),
                   static_cast<unsigned long long>(ds.total_steps()), dataset_digest(ds).c_str());
  const auto stats = ds.level_stats();
  if (!stats.empty()) {
    out += "  level  episodes     steps   mean return (std)  success  mean length\n";
    for (const auto& s : stats)
      out += strformat("  %5d  %8llu  %8llu  %10.3f (%6.3f)  %6.1f%%  %11.1f\n", s.level,
                       static_cast<unsigned long long>(s.episodes),
                       static_cast<unsigned long long>(s.steps), s.mean_return, s.std_return,
                       100.0 * s.success_rate, s.mean_length);
  }
  return out;
}

std::string describe_policy(const PolicySnapshot& p) {
  static const char* kHead[] = {"deterministic", "gaussian", "gaussian_state_std", "categorical"};
  static const char* kActKind[] = {"mean", "argmax", "procedure"};
  std::string out;
  out += strformat("  algorithm: %s\n", p.algorithm.c_str());
  out +=
      strformat("  observations: %u values%s; fields: %s\n", p.obs_dim,
                p.obs_shift.empty() && p.obs_scale.empty()
                    ? ""
                    : strformat(", normalized (clip %g)", static_cast<double>(p.obs_clip)).c_str(),
                describe_fields(p.fields).c_str());
  out += strformat("  actions: %s\n", describe_space(p.act_space).c_str());
  const unsigned head = static_cast<unsigned>(p.head);
  out += strformat("  head: %s%s; act: %s", head < 4 ? kHead[head] : "?",
                   p.squash == Squash::kTanh ? ", tanh squash" : "",
                   p.act_kind < 3 ? kActKind[p.act_kind] : "?");
  if (p.act_kind == LFD_ACT_PROCEDURE) {
    out += strformat(" '%s'", p.procedure.c_str());
    for (const auto& kv : p.procedure_params)
      out += strformat(" %s=%g", kv.first.c_str(), kv.second);
  }
  out += "\n";
  uint64_t total = 0;
  for (const auto& n : p.networks) total += n.num_parameters();
  out += strformat("  networks: %zu, %llu parameters\n", p.networks.size(),
                   static_cast<unsigned long long>(total));
  out += describe_networks(p.networks);
  if (!p.metadata.empty()) out += "  metadata:\n" + describe_map(p.metadata, "    ");
  return out;
}

std::string describe_checkpoint(const LearnerState& s) {
  std::string out;
  out += strformat("  algorithm: %s\n", s.algorithm.c_str());
  if (!s.config.empty()) out += "  config:\n" + describe_map(s.config, "    ");
  out += strformat("  networks: %zu\n", s.networks.size());
  out += describe_networks(s.networks);
  out += strformat("  slots: %zu float, %zu double, %zu u64, %zu string\n", s.floats.size(),
                   s.doubles.size(), s.u64s.size(), s.strings.size());
  // What a learner chose to show of its state: text entries "summary.*".
  std::map<std::string, std::string> summary;
  for (const auto& kv : s.strings)
    if (kv.first.rfind("summary.", 0) == 0) summary[kv.first.substr(8)] = kv.second;
  if (!summary.empty()) out += "  summary:\n" + describe_map(summary, "    ");
  for (size_t i = 0; i < s.datasets.size(); ++i) {
    const Dataset& ds = s.datasets[i];
    out += strformat("  dataset %zu: %zu episodes, %llu steps\n", i, ds.episodes().size(),
                     static_cast<unsigned long long>(ds.total_steps()));
  }
  return out;
}

std::string describe_bytes(const uint8_t* data, size_t size) {
  const EnvelopeHeader h = read_envelope_header(data, size);
  std::string out = header_line(h, size);
  if (h.kind == kKindDataset) {
    DatasetShardInfo info;
    const Dataset ds = parse_dataset_shard(data, size, &info);
    if (info.count > 1)
      out += strformat("  shard %u of %u (%llu episodes in all)\n", info.index, info.count,
                       static_cast<unsigned long long>(info.total_episodes));
    return out + describe_dataset(ds);
  }
  if (h.kind == kKindPolicy) return out + describe_policy(parse_policy(data, size));
  if (h.kind == kKindCheckpoint) return out + describe_checkpoint(parse_checkpoint(data, size));
  fail(LFD_E_FORMAT, "unknown lfd file kind '%s'", h.kind.c_str());
}

std::string describe_file(const std::string& path) {
  const auto bytes = read_file(path);
  try {
    const EnvelopeHeader h = read_envelope_header(bytes.data(), bytes.size());
    if (h.kind == kKindDataset) {
      DatasetShardInfo info;
      parse_dataset_shard(bytes.data(), bytes.size(), &info);
      if (info.count > 1 && info.index == 0) {
        const Dataset ds = load_dataset(path);
        return header_line(h, bytes.size()) +
               strformat("  %u shards: %s .. %s\n", info.count, path.c_str(),
                         dataset_shard_path(path, info.count - 1).c_str()) +
               describe_dataset(ds);
      }
    }
    return describe_bytes(bytes.data(), bytes.size());
  } catch (const Error& e) {
    if (e.what()[0] == '\'') throw;  // already names the path
    throw Error(e.code(), "'" + path + "': " + e.what());
  }
}

}  // namespace lfd
