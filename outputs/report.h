#pragma once
// report.html (one self-contained page: inline SVG and CSS, no script, no network access) and
// report.md. Every time plot shades the attack (grey) and failure (lighter grey) intervals.
//
// `railcosim run` renders them from its run record and the plots thinned while the tables were
// streamed (nothing is read back); `railcosim report DIR` reads a run folder: summary.json into
// a RunRecord, the CSV files with a strict reader (outputs/csv_reader.h) into the same thinned
// plots, so both give the same report for the same run.
#include <string>

#include "outputs/report_series.h"
#include "outputs/run_record.h"

namespace railcosim::outputs {

// Writes report.html and report.md into the existing folder `dir`. `packets_recorded`: whether
// the record's drop counts are known (false only for an old folder without the packet
// accounting and without packets.csv); sections without data say why instead.
void write_report(const RunRecord& record, const ReportSeries& series, const std::string& dir,
                  bool packets_recorded = true);

// summary.json of a run folder. Throws std::runtime_error "DIR/summary.json: error: ..." if it is
// missing, not JSON, or has a value of the wrong type.
RunRecord read_run_record(const std::string& dir);

// What a report is drawn from, read back from a run folder: summary.json and the CSV files
// (strictly: DamagedInputError / CsvError "file:line: error: ..." for a damaged one).
struct RunFolder {
  RunRecord record;
  ReportSeries series;
  bool packets_recorded = true;
};
RunFolder read_run_folder(const std::string& dir);

// The report of a finished run folder. Throws std::runtime_error for a bad summary.json and
// CsvError ("file:line: error: ...") for a damaged CSV file; writes nothing then.
void write_report(const std::string& dir);

}  // namespace railcosim::outputs
