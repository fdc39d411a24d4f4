#pragma once
// The result of a run in five lines, as `railcosim run` prints it before the list of files: what a
// reader wants before opening the report. A pure function of the run record (no files read), so
// the same text can be made from a summary.json read back.
//
//   outcome: completed, 100 s simulated, 3 followers, ideal network; warnings: none
//   errors: |position| final 0.172 m (train 3), peak 18.5 m (train 3); |velocity| final 0.0643 m/s (train 3), peak 10 m/s (train 3)
//   packets: 300 000 samples, 99.4 % suppressed (lowest 99.3 %, train 2); 1 887 sent
//   drops: 500 of 15 344 copies (3.3 %): attack 500, loss 0, queue 0, failure 0
//   detection: 1 of 1 cut-off detected (delay 0.002 s), 0 missed; 0 false alarms
//
// outcome: completed, or diverged at t; the warning codes (their sentences are on stderr and in
//   summary.json), so the fact a reader must not miss is on the first line.
// errors: the largest |position error| and |velocity error| over the followers, at the end of the
//   run and over the whole run, with the train that has it.
// packets: the followers' sampling instants, the share suppressed by the trigger (over all of them,
//   and the lowest train's), the state samples they sent.
// drops: every copy of every message (leader included) and the dropped ones by cause.
// detection: over the (train, cut-off interval) pairs of the ground truth: how many the detector
//   flagged and after what delay, how many it missed; its false alarms; with the trains concerned.
// Numbers: 3 significant digits (times 4; larger values whole, never an exponent), counts in
// groups of three digits ("15 344"), a share below 100 % never rounded up to 100 %.
#include <string>

#include "outputs/run_record.h"

namespace railcosim::outputs {

// Five lines, each ending in '\n'.
std::string run_result_text(const RunRecord& record);

}  // namespace railcosim::outputs
