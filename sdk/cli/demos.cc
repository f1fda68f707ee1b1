// `lfd demos generate` and `lfd demos stats` (stub: being written).
#include "commands.h"
#include "handles.h"

namespace lfd::cli {

int run_generate(const GenerateOptions&) {
  throw Failure(LFD_E_UNSUPPORTED, "lfd demos generate is not built yet");
}
int run_stats(const StatsOptions&) {
  throw Failure(LFD_E_UNSUPPORTED, "lfd demos stats is not built yet");
}

}  // namespace lfd::cli
