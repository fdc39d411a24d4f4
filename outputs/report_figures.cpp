#include "outputs/report_figures.h"

#include <stdexcept>

namespace railcosim::outputs {

// Placeholder while the report's plots are reworked (issue 13); replaced in the same series of commits.
FigureFiles write_figures(const std::string&, const std::string&) {
  throw std::runtime_error("railcosim report --figures: not built yet");
}

}  // namespace railcosim::outputs
