#pragma once
// A table of text cells as the report shows it: HTML (cells escaped) and Markdown. One
// implementation for every table of report.html / report.md (the run's and the packet
// accounting's).
#include <iosfwd>
#include <string>
#include <vector>

namespace railcosim::outputs {

// Escapes < > & " for HTML text and attribute values.
std::string html_escape(const std::string& text);

struct ReportTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // <table> with a thead and a tbody, in a box that scrolls sideways when the table is wider than
  // the page; `id` (optional) becomes the table's id attribute.
  std::string html(const std::string& id = "") const;
  // A pipe table followed by a blank line.
  std::string md() const;
  // The same text written to `out`.
  void write_html(std::ostream& out, const std::string& id = "") const;
  void write_md(std::ostream& out) const;
};

// The same tables a row at a time, for one too long to hold as cells (the packet accounting's
// sender x kind table at 10^4 trains: 3·10^4 rows). begin, then a row per call, then end.
void html_table_begin(std::ostream& out, const std::vector<std::string>& header, const std::string& id = "");
void html_table_row(std::ostream& out, const std::vector<std::string>& cells);
void html_table_end(std::ostream& out);
void md_table_begin(std::ostream& out, const std::vector<std::string>& header);
void md_table_row(std::ostream& out, const std::vector<std::string>& cells);
void md_table_end(std::ostream& out);

}  // namespace railcosim::outputs
