// A small document model for the report: headings, paragraphs, tables and figures, rendered
// once to Markdown and once to HTML so the two never say different things. Tables also go out
// as CSV (for pandas or MATLAB).
#pragma once

#include <string>
#include <vector>

namespace obsverify::reports {

struct ReportTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int verdict_column = -1;  // cells of this column are coloured by verdict in HTML
  std::string csv;          // file name under tables/, empty: not exported
};

struct ReportBlock {
  enum class Kind { kHeading, kParagraph, kTable, kFigure };
  Kind kind;
  int level = 2;
  std::string text;  // heading / paragraph / figure caption
  std::string path;  // figure: relative path of the SVG
  ReportTable table;
};

class ReportDocument {
 public:
  void Heading(int level, std::string text);
  void Paragraph(std::string text);
  void Table(ReportTable table);
  void Figure(std::string path, std::string caption);

  const std::vector<ReportBlock>& blocks() const { return blocks_; }
  int tables() const;
  int figures() const;

  std::string Markdown(const std::string& title) const;
  std::string Html(const std::string& title) const;

 private:
  std::vector<ReportBlock> blocks_;
};

std::string Csv(const ReportTable& t);

}  // namespace obsverify::reports
