// The command's outputs are written beside their target and renamed when complete
// (walkcompass/io/output_file.hpp); an interrupted command (SIGINT, SIGTERM) removes its
// temporary files before it ends, for every sub-command, so the handlers are installed at start.
#include "walkcompass/io/output_file.hpp"

namespace walkcompass::cli {
namespace {

const bool kOutputsRemovedOnSignal = [] {
  io::remove_outputs_on_signal();
  return true;
}();

}  // namespace
}  // namespace walkcompass::cli
