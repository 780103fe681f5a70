#include "reports/report_document.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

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
  if (v.starts_with("reproduced")) return "ok";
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

std::string ReportDocument::Markdown(const std::string& title) const {
  std::string md = "# " + title + "\n\n";
  for (const ReportBlock& b : blocks_) {
    switch (b.kind) {
      case ReportBlock::Kind::kHeading:
        md += fmt::format("{} {}\n\n", std::string(b.level, '#'), b.text);
        break;
      case ReportBlock::Kind::kParagraph:
        md += fmt::format("{}\n\n", b.text);
        break;
      case ReportBlock::Kind::kFigure:
        md += fmt::format("![{}]({})\n\n*{}*\n\n", EscapeMd(b.text), b.path, b.text);
        break;
      case ReportBlock::Kind::kDashboard:
        break;
      case ReportBlock::Kind::kTable: {
        const ReportTable& t = b.table;
        if (!t.caption.empty()) md += fmt::format("**{}**\n\n", t.caption);
        md += "|";
        for (const std::string& h : t.header) md += fmt::format(" {} |", EscapeMd(h));
        md += "\n|";
        for (std::size_t i = 0; i < t.header.size(); ++i) md += " --- |";
        md += "\n";
        for (const auto& row : t.rows) {
          md += "|";
          for (const std::string& c : row) md += fmt::format(" {} |", EscapeMd(c));
          md += "\n";
        }
        if (!t.csv.empty()) md += fmt::format("\n(CSV: [tables/{0}](tables/{0}))\n", t.csv);
        md += "\n";
        break;
      }
    }
  }
  return md;
}

std::string ReportDocument::Html(const std::string& title) const {
  std::string h = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>\n"
      "<style>\nbody{{font-family:Helvetica,Arial,sans-serif;max-width:1150px;margin:2em "
      "auto;padding:0 1em;color:#222;line-height:1.4}}\n"
      "table{{border-collapse:collapse;margin:0.5em 0 1.5em;font-size:0.86em}}\n"
      "th,td{{border:1px solid #ccc;padding:3px 7px;text-align:left;vertical-align:top}}\n"
      "th{{background:#f0f0f0}}\ntd.ok{{background:#dff3df}}\ntd.bad{{background:#f8dcdc}}\n"
      "td.na{{background:#eeeeee;color:#555}}\ncaption{{text-align:left;font-weight:bold;"
      "padding:4px 0}}\nfigure{{margin:1em 0 2em}}\nfigure img{{max-width:100%;border:1px "
      "solid #ddd}}\nfigcaption{{font-size:0.9em;color:#444}}\n.csv{{font-size:0.8em}}\n"
      "</style></head><body>\n<h1>{}</h1>\n",
      EscapeHtml(title), EscapeHtml(title));
  for (const ReportBlock& b : blocks_) {
    switch (b.kind) {
      case ReportBlock::Kind::kHeading:
        h += fmt::format("<h{0}>{1}</h{0}>\n", b.level, EscapeHtml(b.text));
        break;
      case ReportBlock::Kind::kParagraph:
        h += fmt::format("<p>{}</p>\n", EscapeHtml(b.text));
        break;
      case ReportBlock::Kind::kFigure:
        h +=
            fmt::format("<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
                        b.path, EscapeHtml(b.text), EscapeHtml(b.text));
        break;
      case ReportBlock::Kind::kDashboard:
        break;
      case ReportBlock::Kind::kTable: {
        const ReportTable& t = b.table;
        h += "<table>";
        if (!t.caption.empty()) h += fmt::format("<caption>{}</caption>", EscapeHtml(t.caption));
        h += "\n<tr>";
        for (const std::string& c : t.header) h += fmt::format("<th>{}</th>", EscapeHtml(c));
        h += "</tr>\n";
        for (const auto& row : t.rows) {
          h += "<tr>";
          for (std::size_t i = 0; i < row.size(); ++i) {
            const std::string cls =
                static_cast<int>(i) == t.verdict_column ? VerdictClass(row[i]) : "";
            h += cls.empty() ? std::string("<td>") : fmt::format("<td class=\"{}\">", cls);
            h += fmt::format("{}</td>", EscapeHtml(row[i]));
          }
          h += "</tr>\n";
        }
        h += "</table>\n";
        if (!t.csv.empty())
          h += fmt::format("<p class=\"csv\">CSV: <a href=\"tables/{0}\">tables/{0}</a></p>\n",
                           t.csv);
        break;
      }
    }
  }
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
