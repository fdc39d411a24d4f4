#include "outputs/report_table.h"

#include <sstream>

namespace railcosim::outputs {

std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void html_table_begin(std::ostream& o, const std::vector<std::string>& header, const std::string& id) {
  // A table wider than the page scrolls inside its box instead of widening the page.
  o << "<div class=\"table\" style=\"overflow-x:auto;max-width:100%\"><table" << (id.empty() ? "" : " id=\"" + html_escape(id) + "\"") << "><thead><tr>";
  for (const auto& h : header) o << "<th>" << html_escape(h) << "</th>";
  o << "</tr></thead><tbody>\n";
}

void html_table_row(std::ostream& o, const std::vector<std::string>& cells) {
  o << "<tr>";
  for (const auto& c : cells) o << "<td>" << html_escape(c) << "</td>";
  o << "</tr>\n";
}

void html_table_end(std::ostream& o) { o << "</tbody></table></div>\n"; }

void md_table_begin(std::ostream& o, const std::vector<std::string>& header) {
  o << '|';
  for (const auto& h : header) o << ' ' << h << " |";
  o << "\n|";
  for (std::size_t i = 0; i < header.size(); ++i) o << "---|";
  o << '\n';
}

void md_table_row(std::ostream& o, const std::vector<std::string>& cells) {
  o << '|';
  for (const auto& c : cells) o << ' ' << c << " |";
  o << '\n';
}

void md_table_end(std::ostream& o) { o << '\n'; }

void ReportTable::write_html(std::ostream& out, const std::string& id) const {
  html_table_begin(out, header, id);
  for (const auto& r : rows) html_table_row(out, r);
  html_table_end(out);
}

void ReportTable::write_md(std::ostream& out) const {
  md_table_begin(out, header);
  for (const auto& r : rows) md_table_row(out, r);
  md_table_end(out);
}

std::string ReportTable::html(const std::string& id) const {
  std::ostringstream o;
  write_html(o, id);
  return o.str();
}

std::string ReportTable::md() const {
  std::ostringstream o;
  write_md(o);
  return o.str();
}

}  // namespace railcosim::outputs
