#include "reports/report_document.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <utility>

#include "reports/html_assets.h"
#include "reports/xml_escape.h"

namespace obsverify::reports {
namespace {

std::string EscapeHtml(const std::string& s) { return XmlEscape(s); }

std::string EscapeMd(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string VerdictClass(const std::string& v) {
  if (v.starts_with("reproduced-generic")) return "gen";
  if (v.starts_with("reproduced")) return "ok";
  if (v.starts_with("realisation")) return "real";
  if (v.starts_with("differs")) return "bad";
  if (v.starts_with("not-checkable")) return "na";
  return "";
}

}  // namespace

std::string Slug(const std::string& text) {
  std::string out;
  bool dash = false;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '.' || c == '_' || c == '-') {
      if (dash && !out.empty()) out += '-';
      dash = false;
      out += static_cast<char>(std::tolower(u));
    } else {
      dash = true;
    }
  }
  return out.empty() ? "section" : out;
}

std::string ReportDocument::UniqueId(std::string id) {
  const std::string base = id;
  for (int n = 2; std::find(ids_.begin(), ids_.end(), id) != ids_.end(); ++n)
    id = base + "-" + std::to_string(n);
  ids_.push_back(id);
  return id;
}

std::string ReportDocument::Heading(int level, std::string text, std::string id) {
  ReportBlock b{ReportBlock::Kind::kHeading, level, std::move(text), "", {}, "", {}};
  b.id = UniqueId(id.empty() ? Slug(b.text) : std::move(id));
  blocks_.push_back(std::move(b));
  return blocks_.back().id;
}
void ReportDocument::Paragraph(std::string text) {
  blocks_.push_back({ReportBlock::Kind::kParagraph, 0, std::move(text), "", {}, "", {}});
}
std::string ReportDocument::Table(ReportTable table) {
  if (table.id.empty()) {
    const std::string stem = table.csv.substr(0, table.csv.rfind('.'));
    table.id = "tbl-" + Slug(stem.empty() ? table.caption : stem);
  }
  table.id = UniqueId(table.id);
  std::string id = table.id;
  blocks_.push_back({ReportBlock::Kind::kTable, 0, "", "", std::move(table), id, {}});
  return id;
}
void ReportDocument::Figure(std::string path, std::string caption) {
  ReportBlock b{ReportBlock::Kind::kFigure, 0, std::move(caption), std::move(path), {}, "", {}};
  const std::string file = b.path.substr(b.path.rfind('/') + 1);
  b.id = UniqueId("fig-" + Slug(file.substr(0, file.rfind('.'))));
  blocks_.push_back(std::move(b));
}
void ReportDocument::Dashboard(ReportDashboard dashboard) {
  blocks_.push_back(
      {ReportBlock::Kind::kDashboard, 0, "", "", {}, UniqueId("dashboard"), std::move(dashboard)});
}

int ReportDocument::tables() const {
  int n = 0;
  for (const ReportBlock& b : blocks_) n += b.kind == ReportBlock::Kind::kTable;
  return n;
}
int ReportDocument::figures() const {
  int n = 0;
  for (const ReportBlock& b : blocks_) n += b.kind == ReportBlock::Kind::kFigure;
  return n;
}

namespace {

template <class T>
const T* ColumnEntry(const std::vector<std::pair<int, T>>& entries, int column) {
  for (const auto& [c, value] : entries)
    if (c == column) return &value;
  return nullptr;
}

const ReportRowMeta* RowMeta(const ReportTable& t, std::size_t row) {
  return row < t.meta.size() ? &t.meta[row] : nullptr;
}

// A data key as an attribute name and URL query key: lower-case letters, digits, '-' and '_'.
// "q" is the text search, so it is never a select.
std::string DataKey(const std::string& key) {
  std::string out;
  for (char c : key) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_') out += static_cast<char>(std::tolower(u));
  }
  return out == "q" ? "" : out;
}

// Inline SVG needs no namespace declaration in HTML; dropping it keeps URLs out of the page.
std::string InlineSvg(std::string svg) {
  for (const char* ns :
       {" xmlns=\"http://www.w3.org/2000/svg\"", " xmlns:xlink=\"http://www.w3.org/1999/xlink\""})
    for (std::size_t at; (at = svg.find(ns)) != std::string::npos;)
      svg.erase(at, std::char_traits<char>::length(ns));
  return svg;
}

// --- Markdown ---

std::string MdAnchor(const std::string& id) {
  return fmt::format("<a id=\"{}\"></a>", EscapeHtml(id));
}

// Link text and target inside a Markdown table: brackets, pipes, spaces and parentheses escaped.
std::string MdLink(const std::string& text, const std::string& href) {
  std::string label;
  for (char c : EscapeMd(text)) {
    if (c == '[' || c == ']') label += '\\';
    label += c;
  }
  std::string target;
  for (char c : href) {
    if (c == ' ' || c == '(' || c == ')' || c == '|' || c == '<' || c == '>')
      target += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    else
      target += c;
  }
  return fmt::format("[{}]({})", label, target);
}

std::string MdContents(const std::vector<ReportBlock>& blocks) {
  std::string md;
  for (const ReportBlock& b : blocks)
    if (b.kind == ReportBlock::Kind::kHeading && (b.level == 2 || b.level == 3))
      md += fmt::format("{}- {}\n", b.level == 3 ? "  " : "", MdLink(b.text, "#" + b.id));
  return md.empty() ? md : "**Contents**\n\n" + md + "\n";
}

std::string MdTable(const ReportBlock& b) {
  const ReportTable& t = b.table;
  std::string md = MdAnchor(b.id) + (t.caption.empty() ? "\n\n" : "\n");
  if (!t.caption.empty()) md += fmt::format("**{}**\n\n", t.caption);
  md += "|";
  for (const std::string& h : t.header) md += fmt::format(" {} |", EscapeMd(h));
  md += "\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) md += " --- |";
  md += "\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const ReportRowMeta* m = RowMeta(t, r);
    md += "|";
    for (std::size_t i = 0; i < t.rows[r].size(); ++i) {
      const std::string* href = m ? ColumnEntry(m->links, static_cast<int>(i)) : nullptr;
      std::string cell = href ? MdLink(t.rows[r][i], *href) : EscapeMd(t.rows[r][i]);
      if (i == 0 && m && !m->id.empty()) cell = MdAnchor(m->id) + cell;
      md += fmt::format(" {} |", cell);
    }
    md += "\n";
  }
  if (!t.legend.empty()) md += fmt::format("\n{}\n", t.legend);
  if (!t.csv.empty()) md += fmt::format("\n(CSV: [tables/{0}](tables/{0}))\n", t.csv);
  return md + "\n";
}

std::string MdDashboard(const ReportBlock& b) {
  const ReportDashboard& d = b.dashboard;
  int total = 0;
  std::string counts;
  for (const DashboardPart& p : d.parts) {
    total += p.count;
    counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", p.label, p.count);
  }
  std::string md = MdAnchor(b.id) + "\n";
  md += fmt::format("**{} claims:** {}.\n\n", total, counts);
  for (std::size_t i = 0; i < d.findings.size(); ++i) {
    const Finding& f = d.findings[i];
    md += fmt::format("{}. **{}** {}", i + 1, f.title, f.text);
    for (std::size_t k = 0; k < f.links.size(); ++k)
      md += (k == 0 ? " Evidence: " : ", ") + MdLink(f.links[k].text, f.links[k].href);
    md += "\n";
  }
  return d.findings.empty() ? md : md + "\n";
}

// --- HTML ---

std::string Attr(const char* name, const std::string& value) {
  return fmt::format(" {}=\"{}\"", name, EscapeHtml(value));
}

std::string HtmlContents(const std::vector<ReportBlock>& blocks) {
  std::string out;
  bool item = false;  // an <li> of a level-2 heading is open
  bool sub = false;   // its nested <ol> is open
  for (const ReportBlock& b : blocks) {
    if (b.kind != ReportBlock::Kind::kHeading || b.level < 2 || b.level > 3) continue;
    const std::string link =
        fmt::format("<a href=\"#{}\">{}</a>", EscapeHtml(b.id), EscapeHtml(b.text));
    if (b.level == 2) {
      if (sub) out += "</ol>";
      if (item) out += "</li>\n";
      out += "<li>" + link;
      item = true;
      sub = false;
    } else {
      if (!item) out += "<li>";
      if (!sub) out += "\n<ol>";
      out += "<li>" + link + "</li>";
      item = sub = true;
    }
  }
  if (out.empty()) return out;
  if (sub) out += "</ol>";
  return "<nav id=\"toc\"><p class=\"toc-title\">Contents</p>\n<ol>\n" + out +
         "</li>\n</ol></nav>\n";
}

std::string HtmlDashboard(const ReportBlock& b) {
  const ReportDashboard& d = b.dashboard;
  int total = 0;
  for (const DashboardPart& p : d.parts) total += p.count;
  std::string h = "<section class=\"dashboard\"" + Attr("id", b.id) + ">\n";
  if (total > 0) {
    h += "<div class=\"bar\">";
    for (const DashboardPart& p : d.parts)
      if (p.count > 0)
        h += fmt::format("<a{}{} style=\"width:{:.3f}%\"{}>{}</a>", Attr("class", p.css_class),
                         Attr("href", p.href), 100.0 * p.count / total,
                         Attr("title", fmt::format("{}: {}", p.label, p.count)), p.count);
    h += "</div>\n";
  }
  h += "<ul class=\"parts\">";
  for (const DashboardPart& p : d.parts)
    h += fmt::format("<li><a{}><span class=\"sw {}\"></span>{} {}</a></li>", Attr("href", p.href),
                     EscapeHtml(p.css_class), EscapeHtml(p.label), p.count);
  h += "</ul>\n";
  if (!d.findings.empty()) h += "<ol class=\"findings\">\n";
  for (const Finding& f : d.findings) {
    h += fmt::format("<li><b>{}</b> {}", EscapeHtml(f.title), EscapeHtml(f.text));
    for (std::size_t k = 0; k < f.links.size(); ++k)
      h += fmt::format("{}<a{}>{}</a>", k == 0 ? " <span class=\"evidence\">Evidence: " : ", ",
                       Attr("href", f.links[k].href), EscapeHtml(f.links[k].text));
    h += f.links.empty() ? "</li>\n" : "</span></li>\n";
  }
  if (!d.findings.empty()) h += "</ol>\n";
  return h + "</section>\n";
}

// One select per data key (values in order of first appearance), the text search and the count.
std::string FilterForm(const ReportTable& t) {
  std::vector<std::pair<std::string, std::vector<std::string>>> keys;
  for (const ReportRowMeta& m : t.meta)
    for (const auto& [raw, value] : m.data) {
      const std::string key = DataKey(raw);
      if (key.empty()) continue;
      auto it =
          std::find_if(keys.begin(), keys.end(), [&](const auto& k) { return k.first == key; });
      if (it == keys.end()) it = keys.insert(keys.end(), {key, {}});
      if (std::find(it->second.begin(), it->second.end(), value) == it->second.end())
        it->second.push_back(value);
    }
  std::string h = "<form class=\"filters\" hidden" + Attr("data-table", t.id) + ">\n";
  for (const auto& [key, values] : keys) {
    h += fmt::format("<label>{0} <select name=\"{0}\"><option value=\"\">all</option>", key);
    for (const std::string& v : values)
      h += fmt::format("<option{}>{}</option>", Attr("value", v), EscapeHtml(v));
    h += "</select></label>\n";
  }
  return h + fmt::format(
                 "<label>search <input type=\"search\" name=\"q\"></label>\n"
                 "<output>showing {0} of {0}</output>\n</form>\n",
                 t.rows.size());
}

std::string HtmlCell(const ReportTable& t, const std::string& text, int column,
                     const ReportRowMeta* m) {
  std::string cls = column == t.verdict_column ? VerdictClass(text) : "";
  const std::string* extra = m ? ColumnEntry(m->classes, column) : nullptr;
  if (extra) cls += (cls.empty() ? "" : " ") + *extra;
  std::string h = "<td" + (cls.empty() ? std::string() : Attr("class", cls));
  if (const std::string* style = m ? ColumnEntry(m->styles, column) : nullptr)
    h += Attr("style", *style);
  h += ">";
  if (const std::string* href = m ? ColumnEntry(m->links, column) : nullptr)
    h += fmt::format("<a{}>{}</a>", Attr("href", *href), EscapeHtml(text));
  else
    h += EscapeHtml(text);
  if (const std::string* svg = m ? ColumnEntry(m->svgs, column) : nullptr) h += InlineSvg(*svg);
  return h + "</td>";
}

std::string HtmlRow(const ReportTable& t, std::size_t r) {
  const ReportRowMeta* m = RowMeta(t, r);
  std::string h = "<tr";
  if (m && !m->id.empty()) h += Attr("id", m->id);
  if (m)
    for (const auto& [key, value] : m->data)
      if (const std::string k = DataKey(key); !k.empty())
        h += fmt::format(" data-{}=\"{}\"", k, EscapeHtml(value));
  h += ">";
  for (std::size_t i = 0; i < t.rows[r].size(); ++i)
    h += HtmlCell(t, t.rows[r][i], static_cast<int>(i), m);
  return h + "</tr>\n";
}

std::string HtmlTable(const ReportTable& t) {
  std::string h = t.filterable ? FilterForm(t) : "";
  const bool collapse = static_cast<int>(t.rows.size()) > kCollapseRows;
  const std::string csv_link =
      t.csv.empty()
          ? ""
          : fmt::format("<a{}>tables/{}</a>", Attr("href", "tables/" + t.csv), EscapeHtml(t.csv));
  if (collapse)
    h += fmt::format("<details><summary>{}{}({} rows{})</summary>\n", EscapeHtml(t.caption),
                     t.caption.empty() ? "" : " ", t.rows.size(),
                     csv_link.empty() ? "" : "; <span class=\"csv\">CSV: " + csv_link + "</span>");
  h += "<table" + Attr("id", t.id) + ">";
  if (!collapse && !t.caption.empty())
    h += fmt::format("<caption>{}</caption>", EscapeHtml(t.caption));
  h += "\n<thead><tr>";
  for (const std::string& c : t.header) h += fmt::format("<th>{}</th>", EscapeHtml(c));
  h += "</tr></thead>\n<tbody>\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) h += HtmlRow(t, r);
  h += "</tbody></table>\n";
  if (!t.legend.empty()) h += fmt::format("<p class=\"legend\">{}</p>\n", EscapeHtml(t.legend));
  if (collapse) return h + "</details>\n";
  if (!csv_link.empty()) h += "<p class=\"csv\">CSV: " + csv_link + "</p>\n";
  return h;
}

// The script drives filters and collapsed tables; a page with neither needs none.
bool NeedsScript(const std::vector<ReportBlock>& blocks) {
  for (const ReportBlock& b : blocks)
    if (b.kind == ReportBlock::Kind::kTable &&
        (b.table.filterable || static_cast<int>(b.table.rows.size()) > kCollapseRows))
      return true;
  return false;
}

}  // namespace

std::string ReportDocument::Markdown(const std::string& title) const {
  std::string md = "# " + title + "\n\n";
  bool contents = false;  // written before the first heading, after the opening prose
  for (const ReportBlock& b : blocks_) {
    switch (b.kind) {
      case ReportBlock::Kind::kHeading:
        if (!std::exchange(contents, true)) md += MdContents(blocks_);
        md += fmt::format("{}\n{} {}\n\n", MdAnchor(b.id), std::string(b.level, '#'), b.text);
        break;
      case ReportBlock::Kind::kParagraph:
        md += fmt::format("{}\n\n", b.text);
        break;
      case ReportBlock::Kind::kFigure:
        md += fmt::format("{}\n![{}]({})\n\n*{}*\n\n", MdAnchor(b.id), EscapeMd(b.text), b.path,
                          b.text);
        break;
      case ReportBlock::Kind::kDashboard:
        md += MdDashboard(b);
        break;
      case ReportBlock::Kind::kTable:
        md += MdTable(b);
        break;
    }
  }
  return md;
}

std::string ReportDocument::Html(const std::string& title) const {
  std::string h = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<meta name=\"viewport\" content=\"width=device-width\"><title>{0}</title>\n<style>{1}"
      "</style></head><body>\n<h1>{0}</h1>\n",
      EscapeHtml(title), kReportCss);
  h += HtmlContents(blocks_);
  for (const ReportBlock& b : blocks_) {
    switch (b.kind) {
      case ReportBlock::Kind::kHeading:
        h += fmt::format("<h{0}{1}>{2}</h{0}>\n", b.level, Attr("id", b.id), EscapeHtml(b.text));
        break;
      case ReportBlock::Kind::kParagraph:
        h += fmt::format("<p>{}</p>\n", EscapeHtml(b.text));
        break;
      case ReportBlock::Kind::kFigure:
        h += fmt::format("<figure{}><img{}{}><figcaption>{}</figcaption></figure>\n",
                         Attr("id", b.id), Attr("src", b.path), Attr("alt", b.text),
                         EscapeHtml(b.text));
        break;
      case ReportBlock::Kind::kDashboard:
        h += HtmlDashboard(b);
        break;
      case ReportBlock::Kind::kTable:
        h += HtmlTable(b.table);
        break;
    }
  }
  if (NeedsScript(blocks_)) h += fmt::format("<script>{}</script>\n", kReportScript);
  h += "</body></html>\n";
  return h;
}

std::string Csv(const ReportTable& t) {
  auto cell = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) {
      q += c;
      if (c == '"') q += '"';
    }
    q += '"';
    return q;
  };
  std::string out;
  for (std::size_t i = 0; i < t.header.size(); ++i) {
    if (i > 0) out += ',';
    out += cell(t.header[i]);
  }
  out += "\n";
  for (const auto& row : t.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0) out += ',';
      out += cell(row[i]);
    }
    out += "\n";
  }
  return out;
}

}  // namespace obsverify::reports
