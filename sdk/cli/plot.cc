// `lfd plot` (stub: being written).
#include "commands.h"
#include "handles.h"

namespace lfd::cli {

int run_plot(const PlotOptions&) { throw Failure(LFD_E_UNSUPPORTED, "lfd plot is not built yet"); }

}  // namespace lfd::cli
