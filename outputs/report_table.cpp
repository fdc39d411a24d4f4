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

std::string ReportTable::html(const std::string& id) const {
  std::ostringstream o;
  // A table wider than the page scrolls inside its box instead of widening the page.
  o << "<div class=\"table\" style=\"overflow-x:auto;max-width:100%\"><table" << (id.empty() ? "" : " id=\"" + html_escape(id) + "\"") << "><thead><tr>";
  for (const auto& h : header) o << "<th>" << html_escape(h) << "</th>";
  o << "</tr></thead><tbody>\n";
  for (const auto& r : rows) {
    o << "<tr>";
    for (const auto& c : r) o << "<td>" << html_escape(c) << "</td>";
    o << "</tr>\n";
  }
  o << "</tbody></table></div>\n";
  return o.str();
}

std::string ReportTable::md() const {
  std::ostringstream o;
  o << '|';
  for (const auto& h : header) o << ' ' << h << " |";
  o << "\n|";
  for (std::size_t i = 0; i < header.size(); ++i) o << "---|";
  o << '\n';
  for (const auto& r : rows) {
    o << '|';
    for (const auto& c : r) o << ' ' << c << " |";
    o << '\n';
  }
  return o.str() + "\n";
}

}  // namespace railcosim::outputs
