// `lfd expert train` and `lfd expert list` (stub: being written).
#include "commands.h"
#include "handles.h"

namespace lfd::cli {

int run_expert_train(const ExpertTrainOptions&) {
  throw Failure(LFD_E_UNSUPPORTED, "lfd expert train is not built yet");
}
int run_expert_list(const std::string&) {
  throw Failure(LFD_E_UNSUPPORTED, "lfd expert list is not built yet");
}

}  // namespace lfd::cli
