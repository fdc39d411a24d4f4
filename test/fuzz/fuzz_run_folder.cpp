// libFuzzer target: what `railcosim report DIR` reads from a run folder, on arbitrary bytes.
// The first byte selects the reader ('0'..'3' in the seed corpus, any byte modulo 4), the rest is
// the file's content:
//   0  summary.json: nlohmann::json::parse, then outputs::run_record_from_json
//   1  any CSV file: outputs::CsvReader, every field read as text, number and integer
//   2  timeseries.csv: ReportSeries::read_timeseries
//   3  events.csv: ReportSeries::read_events
// Expected: success, a JSON syntax error (json::parse_error), std::runtime_error from
// run_record_from_json (it names the key), CsvError from the CSV readers. A finding: any other
// exception, a crash, a leak, undefined behaviour, or a record read from summary.json whose own
// summary.json (to_json) does not read back.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "outputs/csv_reader.h"
#include "outputs/report_series.h"
#include "outputs/run_record.h"

using namespace railcosim::outputs;

namespace {

// The CSV reader takes a path: each input is written to one file per fuzzing process.
const std::string& csv_path() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("railcosim-fuzz-" + std::to_string(::getpid()) + ".csv")).string();
  return path;
}
void remove_csv() { std::remove(csv_path().c_str()); }

void read_summary(const std::string& text) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    // Not JSON, or a number out of double's range (out_of_range 406, thrown by the parser too):
    // read_run_record reports either as a damaged file with its name.
    return;
  }
  RunRecord record;
  try {
    record = run_record_from_json(json);
  } catch (const std::runtime_error&) {
    return;  // the documented refusal, naming the key
  }
  // What was accepted must survive its own summary.json (a campaign rewrites records).
  (void)run_record_from_json(nlohmann::json::parse(to_json(record).dump()));
}

void read_csv(const std::string& text, int reader) {
  {
    std::ofstream out(csv_path(), std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  try {
    CsvReader csv(csv_path());
    if (reader == 1) {
      while (csv.next()) {
        for (std::size_t c = 0; c < csv.header().size(); ++c) {
          (void)csv.field(c);
          try { (void)csv.number(c, true); } catch (const CsvError&) {}
          try { (void)csv.integer(c); } catch (const CsvError&) {}
        }
      }
    } else {
      ReportSeries series(3);
      if (reader == 2) series.read_timeseries(csv);
      else series.read_events(csv);
    }
  } catch (const CsvError&) {
    // The documented refusal: file:line: error: ...
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool registered = (std::atexit(remove_csv), true);
  (void)registered;
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const int reader = data[0] % 4;
  if (reader == 0) read_summary(text);
  else read_csv(text, reader);
  return 0;
}
