#pragma once
// `railcosim report DIR --figures OUT`: every plot of a run folder's report as a standalone SVG
// file, named after the paper's figure where one corresponds (fig04-velocity-error.svg, ...;
// docs/outputs.md lists them), plus a PDF and a PNG of each when librsvg's rsvg-convert is on
// PATH. The same plots as report.html, from the same data (outputs/report_plots.h).
#include <string>
#include <vector>

namespace railcosim::outputs {

struct FigureFiles {
  std::vector<std::string> written;  // paths, in the order written
  std::string note;                  // e.g. "rsvg-convert not found: SVG only"; empty otherwise
};

// Reads the run folder like write_report(dir) (DamagedInputError for a damaged folder, before
// anything is written) and writes the figures into `out_dir`. `out_dir` may not exist yet, be
// an empty folder, or a folder railcosim wrote figures into before (it holds the marker
// `.railcosim-figures` and nothing but .svg/.pdf/.png files), whose figures are then replaced;
// anything else is refused with OutputExistsError and left as it is. A symbolic link to such a
// folder stands for the folder: the figures go into its target and the link stays (a link to
// nothing or to a file is refused, saying so). The folder is built beside it (the target) and
// renamed when complete; `written` names the files as `out_dir` does (through the link). `note` also says which plots a folder without timeseries.csv or
// events.csv cannot have.
FigureFiles write_figures(const std::string& run_dir, const std::string& out_dir);

// The check write_figures makes of `out_dir` first (OutputExistsError), for a caller that wants
// to refuse it before a run (`railcosim run --figures`). With `run_dir`, also refuses a figures
// folder that is the run folder itself (the run would write it, and the figures then find it
// full of files that are not theirs).
void check_figures_folder(const std::string& out_dir, const std::string& run_dir = {});

}  // namespace railcosim::outputs
