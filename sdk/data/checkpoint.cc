#include "data/checkpoint.h"

namespace lfd {
namespace {

template <typename Map>
void prefix_into(const Map& from, const std::string& prefix, Map* to) {
  for (const auto& kv : from) (*to)[prefix + kv.first] = kv.second;
}

template <typename Map>
void unprefix_into(const Map& from, const std::string& prefix, Map* to) {
  for (const auto& kv : from)
    if (kv.first.compare(0, prefix.size(), prefix) == 0)
      (*to)[kv.first.substr(prefix.size())] = kv.second;
}

}  // namespace

void nest_state(const LearnerState& inner, const std::string& prefix, LearnerState* outer) {
  prefix_into(inner.u64s, prefix, &outer->u64s);
  prefix_into(inner.floats, prefix, &outer->floats);
  prefix_into(inner.doubles, prefix, &outer->doubles);
  prefix_into(inner.strings, prefix, &outer->strings);
  for (NetworkData nd : inner.networks) {
    nd.name = prefix + nd.name;
    outer->networks.push_back(std::move(nd));
  }
}

LearnerState unnest_state(const LearnerState& outer, const std::string& prefix,
                          const std::string& algorithm,
                          const std::map<std::string, std::string>& config,
                          const std::vector<Dataset>& datasets) {
  LearnerState in;
  in.algorithm = algorithm;
  in.config = config;
  in.datasets = datasets;
  unprefix_into(outer.u64s, prefix, &in.u64s);
  unprefix_into(outer.floats, prefix, &in.floats);
  unprefix_into(outer.doubles, prefix, &in.doubles);
  unprefix_into(outer.strings, prefix, &in.strings);
  for (const NetworkData& nd : outer.networks)
    if (nd.name.compare(0, prefix.size(), prefix) == 0) {
      in.networks.push_back(nd);
      in.networks.back().name = nd.name.substr(prefix.size());
    }
  return in;
}

}  // namespace lfd
