#pragma once
// A table of text cells as the report shows it: HTML (cells escaped) and Markdown. One
// implementation for every table of report.html / report.md (the run's and the packet
// accounting's).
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
};

}  // namespace railcosim::outputs
