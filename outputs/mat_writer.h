#pragma once
// results.mat (`outputs: {mat: true}`): the run for MATLAB and Octave, written with Debian's
// libmatio as a MAT v5 file (zlib-compressed variables; `load results.mat` in MATLAB >= 7 and in
// Octave). Variables (docs/outputs.md "results.mat"):
//   timeseries, events, packets  1x1 structs, one field per column of timeseries.csv, events.csv
//                                and packets.csv, each a rows x 1 column in file row order: numbers
//                                as double (an empty CSV field is NaN), the text columns (events:
//                                event, detail; packets: kind, outcome, link) as rows x width char
//                                matrices padded with spaces (cellstr() gives the strings). A CSV
//                                the scenario does not write (outputs.files) has no variable.
//   summary                      summary.json as a struct: objects -> 1x1 structs (keys that are
//                                not MATLAB names get an `x` prefix and `_` for other characters),
//                                numbers -> double (integers beyond 2^53 -> int64/uint64), strings
//                                -> char row, booleans -> logical, null -> [] (0x0 double), arrays
//                                of numbers -> 1xn double, any other array -> 1xn cell.
//
// WHY READ THE CSVs BACK. MAT v5 has no way to append to a variable (matio 1.5.23's
// Mat_VarWriteInfo/Mat_VarWriteData return 13, not supported; Mat_VarWriteAppend needs MAT v7.3,
// i.e. HDF5, whose files carry object times: the same variable written twice a second apart gave
// different bytes). So the series are not buffered during the run: when the run is over (the simulation freed), each committed CSV is read back with the
// strict reader (outputs/csv_reader.h) and its columns are held while its variable is written:
// 8 bytes per number (a text column: 2 bytes per row and character of its widest field), one file
// at a time (fifty-trains.yaml: 327 MB peak instead of 34 MB; docs/outputs.md).
// The values are those of the CSV (shortest round-trip decimals, so every double is exact).
//
// DETERMINISM. A fixed header text (no date), so the same run gives the same bytes (summary's
// wall_time_s and command_line aside, as in summary.json).
//
// ERRORS. Written as results.mat.tmp, read back whole (its element layout, then every variable
// inflated: matio does not check all its writes) and renamed; any failure (matio's message
// included) throws WriteError naming the file and leaves no results.mat or .tmp behind.
#include <string>

#include <nlohmann/json.hpp>

namespace railcosim::outputs {

// Writes DIR/results.mat from the CSV files present in DIR and `summary` (to_json of the record).
void write_results_mat(const std::string& dir, const nlohmann::ordered_json& summary);

// The MATLAB name for a summary.json key: every character other than an ASCII letter, digit or
// '_' becomes '_', an 'x' is put in front unless it then starts with a letter, and it is cut to
// 63 characters ("0" -> "x0", "radio_up:3" -> "radio_up_3").
std::string mat_field_name(const std::string& key);

}  // namespace railcosim::outputs
