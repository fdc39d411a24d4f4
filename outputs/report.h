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

// Writes report.html and report.md into the existing folder `dir`.
void write_report(const RunRecord& record, const ReportSeries& series, const std::string& dir);

// summary.json of a run folder. Throws std::runtime_error "DIR/summary.json: error: ..." if it is
// missing, not JSON, or has a value of the wrong type.
RunRecord read_run_record(const std::string& dir);

// The report of a finished run folder. Throws std::runtime_error for a bad summary.json and
// CsvError ("file:line: error: ...") for a damaged CSV file; writes nothing then.
void write_report(const std::string& dir);

}  // namespace railcosim::outputs
