// reports/: escaping of HTML, Markdown and CSV, the exact text of a small rendered document,
// the report's section order, the typed output error of `reproduce`, and the report of a
// project of its own (a claims file with a title) beside the paper's.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include "reports/gnuplot.h"
#include "reports/matrix_section.h"
#include "reports/process.h"
#include "reports/report_document.h"
#include "reports/report_sections.h"
#include "reports/report_writer.h"
#include "reports/svg_strip.h"
#include "solvers/loop/simulate.h"
#include "studies/runner/study_runner.h"
#include "studies/spec/study_file.h"
#include "studies/spec/toml_reader.h"

namespace obsverify::reports {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, so parallel runs of the suite do not share files.
fs::path TempDir() {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::temp_directory_path() /
      ("obsverify_reports_test_" + std::string(info->name()) + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

ReportTable SmallTable() {
  ReportTable t;
  t.caption = "Runs";
  t.header = {"run", "verdict"};
  t.rows = {{"a|b", "reproduced"}, {"c, \"d\"", "differs (x2)"}};
  t.verdict_column = 1;
  t.csv = "runs.csv";
  return t;
}

TEST(ReportDocument, HtmlEscapesMarkupCharacters) {
  ReportDocument doc;
  doc.Paragraph("a < b && c > \"d\"");
  const std::string html = doc.Html("T & <t>");
  EXPECT_NE(html.find("<title>T &amp; &lt;t&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<p>a &lt; b &amp;&amp; c &gt; &quot;d&quot;</p>\n"), std::string::npos);
  EXPECT_EQ(html.find("a < b"), std::string::npos);
}

TEST(ReportDocument, MarkdownEscapesPipesAndNewlinesInCells) {
  ReportDocument doc;
  ReportTable t;
  t.header = {"x|y"};
  t.rows = {{"one\ntwo"}};
  doc.Table(t);
  EXPECT_EQ(doc.Markdown("T"),
            "# T\n\n<a id=\"tbl-section\"></a>\n\n| x\\|y |\n| --- |\n| one two |\n\n");
}

TEST(ReportDocument, CsvQuotesCommasQuotesAndNewlines) {
  ReportTable t;
  t.header = {"plain", "with,comma"};
  t.rows = {{"say \"hi\"", "line\nbreak"}, {"x", "y"}};
  EXPECT_EQ(Csv(t), "plain,\"with,comma\"\n\"say \"\"hi\"\"\",\"line\nbreak\"\nx,y\n");
}

TEST(ReportDocument, RendersASmallDocumentToMarkdownExactly) {
  ReportDocument doc;
  doc.Paragraph("Intro.");
  doc.Heading(2, "Section");
  doc.Paragraph("Text.");
  doc.Table(SmallTable());
  doc.Figure("plots/p.svg", "A | plot");
  EXPECT_EQ(doc.tables(), 1);
  EXPECT_EQ(doc.figures(), 1);
  EXPECT_EQ(
      doc.Markdown("Title"),
      "# Title\n\nIntro.\n\n**Contents**\n\n- [Section](#section)\n\n<a id=\"section\"></a>\n"
      "## Section\n\nText.\n\n<a id=\"tbl-runs\"></a>\n**Runs**\n\n| run | verdict |\n"
      "| --- | --- |\n| a\\|b | reproduced |\n| c, \"d\" | differs (x2) |\n\n(CSV: "
      "[tables/runs.csv](tables/runs.csv))\n\n<a id=\"fig-p\"></a>\n![A \\| plot](plots/p.svg)"
      "\n\n*A | plot*\n\n");
}

TEST(ReportDocument, RendersASmallDocumentToHtmlWithVerdictClasses) {
  ReportDocument doc;
  doc.Table(SmallTable());
  const std::string html = doc.Html("Title");
  const std::string body = html.substr(html.find("<h1>"));
  EXPECT_EQ(body,
            "<h1>Title</h1>\n<table id=\"tbl-runs\"><caption>Runs</caption>\n<thead><tr><th>run"
            "</th><th>verdict</th></tr></thead>\n<tbody>\n<tr><td>a|b</td><td class=\"ok\">"
            "reproduced</td></tr>\n<tr><td>c, &quot;d&quot;</td><td class=\"bad\">differs (x2)"
            "</td></tr>\n</tbody></table>\n<p class=\"csv\">CSV: <a href=\"tables/runs.csv\">"
            "tables/runs.csv</a></p>\n</body></html>\n");
}

TEST(ReportDocument, NewVerdictsGetTheirOwnClasses) {
  ReportDocument doc;
  ReportTable t;
  t.header = {"verdict"};
  t.rows = {{"reproduced-generic"}, {"realisation"}, {"not-checkable"}};
  t.verdict_column = 0;
  doc.Table(t);
  const std::string html = doc.Html("T");
  EXPECT_NE(html.find("<td class=\"gen\">reproduced-generic</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td class=\"real\">realisation</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td class=\"na\">not-checkable</td>"), std::string::npos) << html;
}

// Every id="..." of a page, in order.
std::vector<std::string> Ids(const std::string& html) {
  std::vector<std::string> ids;
  const std::regex id(" id=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), id); it != std::sregex_iterator();
       ++it)
    ids.push_back((*it)[1]);
  return ids;
}

TEST(ReportDocument, HeadingTableAndFigureIdsAreUniqueAndDeduplicated) {
  ReportDocument doc;
  EXPECT_EQ(doc.Heading(2, "Table 6: runs"), "table-6-runs");
  EXPECT_EQ(doc.Heading(3, "Table 6: runs"), "table-6-runs-2");
  EXPECT_EQ(doc.Heading(2, "Own", "table6"), "table6");
  EXPECT_EQ(doc.Heading(2, "Contents", "toc"), "toc-2");  // the page's contents own "toc"
  EXPECT_EQ(doc.Table(SmallTable()), "tbl-runs");
  EXPECT_EQ(doc.Table(SmallTable()), "tbl-runs-2");
  doc.Figure("plots/p.svg", "P");
  doc.Figure("plots/p.svg", "P again");
  const std::string html = doc.Html("T");
  EXPECT_NE(html.find("<h2 id=\"table-6-runs\">Table 6: runs</h2>"), std::string::npos) << html;
  EXPECT_NE(html.find("<h3 id=\"table-6-runs-2\">Table 6: runs</h3>"), std::string::npos);
  EXPECT_NE(html.find("<h2 id=\"table6\">Own</h2>"), std::string::npos);
  EXPECT_NE(html.find("<table id=\"tbl-runs-2\">"), std::string::npos);
  EXPECT_NE(html.find("<figure id=\"fig-p-2\"><img src=\"plots/p.svg\""), std::string::npos);
  std::vector<std::string> ids = Ids(html);
  EXPECT_EQ(ids, (std::vector<std::string>{"toc", "table-6-runs", "table-6-runs-2", "table6",
                                           "toc-2", "tbl-runs", "tbl-runs-2", "fig-p", "fig-p-2"}));
}

TEST(ReportDocument, TheContentsListEveryLevel2And3HeadingInOrder) {
  ReportDocument doc;
  doc.Paragraph("Intro.");
  doc.Heading(2, "A");
  doc.Heading(3, "A.1");
  doc.Heading(3, "A.2");
  doc.Heading(4, "A.2.x");
  doc.Heading(2, "B");
  doc.Heading(2, "C & D");
  doc.Heading(3, "C.1");
  const std::string html = doc.Html("T");
  const std::size_t toc = html.find("<nav id=\"toc\">");
  ASSERT_NE(toc, std::string::npos) << html;
  // After the title, before the first block.
  EXPECT_LT(html.find("<h1>T</h1>"), toc);
  EXPECT_LT(toc, html.find("<p>Intro.</p>"));
  EXPECT_EQ(html.substr(toc, html.find("</nav>") + 6 - toc),
            "<nav id=\"toc\"><p class=\"toc-title\">Contents</p>\n<ol>\n<li><a href=\"#a\">A</a>\n"
            "<ol><li><a href=\"#a.1\">A.1</a></li><li><a href=\"#a.2\">A.2</a></li></ol></li>\n"
            "<li><a href=\"#b\">B</a></li>\n<li><a href=\"#c-d\">C &amp; D</a>\n<ol><li><a "
            "href=\"#c.1\">C.1</a></li></ol></li>\n</ol></nav>");
  EXPECT_EQ(html.find("A.2.x</a>"), std::string::npos);
  // A document without headings has no contents.
  ReportDocument plain;
  plain.Paragraph("x");
  EXPECT_EQ(plain.Html("T").find("<nav"), std::string::npos);
}

ReportTable MetaTable() {
  ReportTable t;
  t.id = "claims";
  t.header = {"claim", "where", "verdict", "strip"};
  t.rows = {{"t6.a", "Table 6", "differs", "0.5"}, {"t2.b", "Table 2", "reproduced", "1"}};
  t.verdict_column = 2;
  ReportRowMeta a;
  a.id = "claim-t6.a";
  a.data = {{"verdict", "differs"}, {"section", "Table 6"}};
  a.links = {{1, "#table-6"}};
  a.classes = {{2, "key"}, {3, "m"}};
  a.styles = {{3, "background:#f4a582"}};
  a.svgs = {{3, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"4\"><rect/></svg>"}};
  ReportRowMeta b;
  b.id = "claim-t2.b";
  b.data = {{"verdict", "reproduced"}, {"section", "Table 2"}};
  t.meta = {a, b};
  return t;
}

TEST(ReportDocument, ARowWithMetaGetsItsIdDataLinksClassesStylesAndSvg) {
  ReportDocument doc;
  doc.Table(MetaTable());
  const std::string html = doc.Html("T");
  EXPECT_NE(html.find("<tr id=\"claim-t6.a\" data-verdict=\"differs\" data-section=\"Table 6\">"
                      "<td>t6.a</td><td><a href=\"#table-6\">Table 6</a></td><td class=\"bad key\">"
                      "differs</td><td class=\"m\" style=\"background:#f4a582\">0.5<svg "
                      "width=\"4\"><rect/></svg></td></tr>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<tr id=\"claim-t2.b\" data-verdict=\"reproduced\" data-section=\"Table "
                      "2\"><td>t2.b</td><td>Table 2</td><td class=\"ok\">reproduced</td><td>1</td>"
                      "</tr>"),
            std::string::npos)
      << html;
  // The inline SVG's namespace is dropped: the page holds no URL.
  EXPECT_EQ(html.find("http"), std::string::npos);
  // Not filterable: no form, and no script is needed.
  EXPECT_EQ(html.find("<form"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

TEST(ReportDocument, AHostileIdOrDataValueIsEscapedInAttributes) {
  ReportDocument doc;
  ReportTable t = MetaTable();
  t.id = "x\"><script>alert(1)</script>";
  t.meta[0].id = "claim-\"><script>";
  t.meta[0].data = {{"verdict", "\"><script>alert(1)</script>"}, {"bad\"key><", "v"}};
  t.meta[0].links = {{0, "#\"><script>"}};
  t.meta[0].styles = {{3, "\"><script>"}};
  t.meta[0].classes = {{3, "a\"b"}};
  t.filterable = true;
  doc.Table(t);
  const std::string html = doc.Html("T");
  const std::string tags = html.substr(0, html.rfind("<script>"));  // the page's own script aside
  EXPECT_EQ(tags.find("<script"), std::string::npos) << tags;
  EXPECT_NE(html.find("<tr id=\"claim-&quot;&gt;&lt;script&gt;\" data-verdict=\"&quot;&gt;&lt;"
                      "script&gt;alert(1)&lt;/script&gt;\" data-badkey=\"v\">"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<table id=\"x&quot;&gt;&lt;script&gt;alert(1)&lt;/script&gt;\">"),
            std::string::npos);
  EXPECT_NE(html.find("<a href=\"#&quot;&gt;&lt;script&gt;\">"), std::string::npos);
  EXPECT_NE(html.find(" style=\"&quot;&gt;&lt;script&gt;\""), std::string::npos);
  EXPECT_NE(html.find(" class=\"a&quot;b\""), std::string::npos);
  EXPECT_NE(html.find("<option value=\"&quot;&gt;&lt;script&gt;alert(1)&lt;/script&gt;\">"),
            std::string::npos);
}

ReportTable RowsTable(int n) {
  ReportTable t;
  t.caption = "Long";
  t.header = {"i"};
  for (int i = 0; i < n; ++i) t.rows.push_back({std::to_string(i)});
  t.csv = "long.csv";
  return t;
}

TEST(ReportDocument, ATableOfMoreThanCollapseRowsIsCollapsedWithItsCsvLink) {
  ReportDocument doc;
  doc.Table(RowsTable(kCollapseRows + 1));
  const std::string html = doc.Html("T");
  EXPECT_NE(html.find("<details><summary>Long (41 rows; <span class=\"csv\">CSV: <a "
                      "href=\"tables/long.csv\">tables/long.csv</a></span>)</summary>\n<table "
                      "id=\"tbl-long\">\n<thead>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<tr><td>40</td></tr>\n</tbody></table>\n</details>\n"), std::string::npos);
  EXPECT_NE(html.find("<script>"), std::string::npos);  // opens it for a link into it
  // Markdown shows every row.
  EXPECT_NE(doc.Markdown("T").find("| 40 |"), std::string::npos);
  ReportDocument short_doc;
  short_doc.Table(RowsTable(kCollapseRows));
  const std::string open = short_doc.Html("T");
  EXPECT_EQ(open.find("<details"), std::string::npos);
  EXPECT_NE(open.find("<table id=\"tbl-long\"><caption>Long</caption>"), std::string::npos);
  EXPECT_EQ(open.find("<script"), std::string::npos);
}

TEST(ReportDocument, AFilterableTableGetsAHiddenFormAndTheScript) {
  ReportDocument doc;
  ReportTable t = MetaTable();
  t.meta[1].data.push_back({"expected", "unexpected"});
  t.meta.push_back(t.meta[0]);
  t.meta[2].id = "claim-c";
  t.rows.push_back(t.rows[0]);
  t.filterable = true;
  doc.Table(t);
  const std::string html = doc.Html("T");
  const std::size_t form = html.find("<form class=\"filters\" hidden data-table=\"claims\">\n");
  ASSERT_NE(form, std::string::npos) << html;
  EXPECT_LT(form, html.find("<table id=\"claims\">"));
  EXPECT_NE(html.find("<label>verdict <select name=\"verdict\"><option value=\"\">all</option>"
                      "<option value=\"differs\">differs</option><option value=\"reproduced\">"
                      "reproduced</option></select></label>\n<label>section <select "
                      "name=\"section\"><option value=\"\">all</option><option value=\"Table 6\">"
                      "Table 6</option><option value=\"Table 2\">Table 2</option></select>"
                      "</label>\n<label>expected <select name=\"expected\"><option value=\"\">all"
                      "</option><option value=\"unexpected\">unexpected</option></select></label>\n"
                      "<label>search <input type=\"search\" name=\"q\"></label>\n<output>showing 3 "
                      "of 3</output>\n</form>\n"),
            std::string::npos)
      << html;
  const std::size_t script = html.find("<script>");
  ASSERT_NE(script, std::string::npos);
  EXPECT_LT(html.find("</table>"), script);
  for (const char* part : {"location.search", "history.replaceState", "beforeprint", "hashchange",
                           "tr.hidden = !match"})
    EXPECT_NE(html.find(part, script), std::string::npos) << part;
  EXPECT_EQ(html.find("http"), std::string::npos);
}

TEST(ReportDocument, TheDashboardIsABarOfLinkedSegmentsAndANumberedListOfFindings) {
  ReportDocument doc;
  doc.Dashboard({{{"reproduced", 3, "ok", "?verdict=reproduced#claims"},
                  {"differs", 1, "bad", "?verdict=differs#claims"},
                  {"realisation", 0, "real", "?verdict=realisation#claims"}},
                 {{"Table 6 & signs",
                   "Why <it> differs.",
                   {{"t6.a", "#claim-t6.a"}, {"t6.b", "#claim-t6.b"}}},
                  {"Round-off", "Text.", {}}}});
  const std::string html = doc.Html("T");
  EXPECT_NE(
      html.find("<section class=\"dashboard\" id=\"dashboard\">\n<div class=\"bar\"><a "
                "class=\"ok\" href=\"?verdict=reproduced#claims\" style=\"width:75.000%\" "
                "title=\"reproduced: 3\">3</a><a class=\"bad\" href=\"?verdict=differs#claims\" "
                "style=\"width:25.000%\" title=\"differs: 1\">1</a></div>\n"),
      std::string::npos)
      << html;
  EXPECT_NE(html.find("<li><a href=\"?verdict=realisation#claims\"><span class=\"sw real\"></span>"
                      "realisation 0</a></li>"),
            std::string::npos);
  EXPECT_NE(
      html.find("<ol class=\"findings\">\n<li><b>Table 6 &amp; signs</b> Why &lt;it&gt; "
                "differs. <span class=\"evidence\">Evidence: <a href=\"#claim-t6.a\">t6.a</a>, "
                "<a href=\"#claim-t6.b\">t6.b</a></span></li>\n<li><b>Round-off</b> Text."
                "</li>\n</ol>\n</section>\n"),
      std::string::npos);
  EXPECT_EQ(doc.Markdown("T"),
            "# T\n\n<a id=\"dashboard\"></a>\n**4 claims:** reproduced 3, differs 1, realisation 0."
            "\n\n1. **Table 6 & signs** Why <it> differs. Evidence: [t6.a](#claim-t6.a), "
            "[t6.b](#claim-t6.b)\n2. **Round-off** Text.\n\n");
}

TEST(ReportDocument, MarkdownHasTheContentsAndTheSameAnchorsAsTheHtml) {
  ReportDocument doc;
  doc.Heading(2, "All claims");
  doc.Heading(3, "Sub (x)");
  ReportTable t = MetaTable();
  doc.Table(t);
  const std::string md = doc.Markdown("T");
  EXPECT_EQ(md.rfind("# T\n\n**Contents**\n\n- [All claims](#all-claims)\n  - [Sub (x)](#sub-x)\n\n"
                     "<a id=\"all-claims\"></a>\n## All claims\n\n<a id=\"sub-x\"></a>\n### Sub (x)"
                     "\n\n<a id=\"claims\"></a>\n\n| claim |",
                     0),
            0U)
      << md;
  EXPECT_NE(md.find("| <a id=\"claim-t6.a\"></a>t6.a | [Table 6](#table-6) | differs | 0.5 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| <a id=\"claim-t2.b\"></a>t2.b | Table 2 |"), std::string::npos);
  // Every anchor of the Markdown is an id of the page.
  const std::string html = doc.Html("T");
  const std::regex anchor("<a id=\"([^\"]*)\"></a>");
  int n = 0;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), anchor); it != std::sregex_iterator();
       ++it, ++n)
    EXPECT_NE(html.find(" id=\"" + (*it)[1].str() + "\""), std::string::npos) << (*it)[1];
  EXPECT_EQ(n, 5);
}

TEST(Reproduce, RefusesAFolderThatIsNotAReportWithAnOutputError) {
  const fs::path dir = TempDir();
  std::ofstream(dir / "precious.txt") << "keep me\n";
  ReproduceOptions o;
  o.data_dir = std::string(OBSVERIFY_SOURCE_DIR) + "/data";
  o.out_dir = dir.string();
  EXPECT_THROW(Reproduce(o), OutputError);
  EXPECT_TRUE(fs::exists(dir / "precious.txt"));
  fs::remove_all(dir);
}

TEST(Reproduce, AFileInPlaceOfTheFolderIsAnOutputError) {
  const fs::path dir = TempDir();
  std::ofstream(dir / "report") << "a file\n";
  ReproduceOptions o;
  o.data_dir = std::string(OBSVERIFY_SOURCE_DIR) + "/data";
  o.out_dir = (dir / "report").string();
  EXPECT_THROW(Reproduce(o), OutputError);
  fs::remove_all(dir);
}

constexpr const char* kStudy = R"([study]
id = "mine"
[[run]]
id = "r"
scheme = "ii"
T = 1
[[trace]]
id = "t"
run = "r"
)";

std::string LoadError(const std::string& extra) {
  const fs::path dir = TempDir();
  const fs::path file = dir / "mine.toml";
  std::ofstream(file) << kStudy << extra;
  try {
    LoadStudy(file.string());
  } catch (const DataFileError& e) {
    fs::remove_all(dir);
    return e.what();
  }
  fs::remove_all(dir);
  return "";
}

TEST(StudyFigureEntries, ReadsTracesSpectraFiguresAndSweeps) {
  const fs::path dir = TempDir();
  std::ofstream(dir / "mine.toml") << kStudy << R"(
[[spectrum]]
id = "s"
traces = ["t"]
from = 0.5
bands = [{ name = "low", lo_hz = 0, hi_hz = 5 }, { name = "top", lo_nyquist = 0.8, hi_nyquist = 1 }]
[[figure]]
id = "f"
traces = ["t"]
signal = "u"
[[work_precision]]
id = "w"
scheme = "ii"
T = 1
solvers = ["euler"]
dts = [1e-3]
)";
  const Study s = LoadStudy((dir / "mine.toml").string());
  ASSERT_EQ(s.traces.size(), 1u);
  EXPECT_EQ(s.traces[0].label, "r");  // the run's label
  ASSERT_EQ(s.spectra.size(), 1u);
  ASSERT_EQ(s.spectra[0].bands.size(), 2u);
  EXPECT_TRUE(s.spectra[0].bands[1].lo_nyquist);
  EXPECT_DOUBLE_EQ(s.spectra[0].bands[1].lo, 0.8);
  EXPECT_EQ(s.spectra[0].plot, "spectrum_s");
  ASSERT_EQ(s.figures.size(), 1u);
  ASSERT_EQ(s.work_precision.size(), 1u);
  EXPECT_EQ(s.work_precision[0].T, 1);
  fs::remove_all(dir);
}

TEST(StudyFigureEntries, RefusesBadEntriesNamingTheFileAndKey) {
  const std::string unknown_run = LoadError("[[trace]]\nid = \"u\"\nrun = \"nope\"\n");
  EXPECT_NE(unknown_run.find("mine.toml:"), std::string::npos) << unknown_run;
  EXPECT_NE(unknown_run.find("trace 'u': no [[run]] or [[rig_run]] 'nope'"), std::string::npos)
      << unknown_run;
  const std::string unknown_trace =
      LoadError("[[figure]]\nid = \"f\"\ntraces = [\"x\"]\nsignal = \"u\"\n");
  EXPECT_NE(unknown_trace.find("figure 'f': no [[trace]] 'x'"), std::string::npos) << unknown_trace;
  const std::string band = LoadError(
      "[[spectrum]]\nid = \"s\"\ntraces = [\"t\"]\nbands = [{ name = \"b\", lo_hz = 0 }]\n");
  EXPECT_NE(band.find("band 'b' needs one of 'hi_hz' and 'hi_nyquist'"), std::string::npos) << band;
  const std::string signal =
      LoadError("[[figure]]\nid = \"f\"\ntraces = [\"t\"]\nsignal = \"v\"\n");
  EXPECT_NE(signal.find("unknown signal 'v'"), std::string::npos) << signal;
  const std::string rig = LoadError(
      "[[rig_run]]\nid = \"g\"\n[[trace]]\nid = \"tg\"\nrun = \"g\"\n[[figure]]\nid = "
      "\"f\"\ntraces = [\"tg\"]\nsignal = \"e1\"\n");
  EXPECT_NE(rig.find("trace 'tg' of a [[rig_run]] records only 'u'"), std::string::npos) << rig;
  const std::string sweep = LoadError("[[work_precision]]\nid = \"w\"\ndt = 1e-3\n");
  EXPECT_NE(sweep.find("'dt' is set per point by the sweep"), std::string::npos) << sweep;
  const std::string claims = LoadError(
      "[[spectrum]]\nid = \"s\"\ntraces = [\"t\"]\nbands = [{ name = \"b\", lo_hz = 0, hi_hz = "
      "1 }]\nclaims = { t = { other = \"c\" } }\n");
  EXPECT_NE(claims.find("claims.t: no band 'other'"), std::string::npos) << claims;
}

constexpr const char* kSpectrumStudy = R"(
[[spectrum]]
id = "s"
traces = ["t"]
bands = [{ name = "all", lo_hz = 0, hi_nyquist = 1 }, { name = "low", lo_hz = 0, hi_hz = 5 }]
comb = 4
)";

TEST(StudyFigureEntries, TheRunnerRecordsTracesAndSpectraOnlyWhenAsked) {
  const fs::path dir = TempDir();
  std::ofstream(dir / "mine.toml") << kStudy << kSpectrumStudy;
  const std::vector<Study> studies{LoadStudy((dir / "mine.toml").string())};
  const StudySet plain = StudySet::Run(studies, RunnerOptions{1, false});
  EXPECT_TRUE(plain.results()[0].traces.empty());
  RunnerOptions o{1, false};
  o.figures = true;
  const StudySet set = StudySet::Run(studies, o);
  const StudyResults& r = set.results()[0];
  ASSERT_EQ(r.traces.size(), 1u);
  EXPECT_EQ(r.traces[0].t.size(), 1001u);  // t = 0, 1 ms, ..., 1 s
  EXPECT_EQ(r.traces[0].signals.at("u").size(), 1001u);
  ASSERT_EQ(r.spectra.size(), 1u);
  ASSERT_TRUE(r.spectra[0].bands[0].has_value());
  // [0, f_N] holds all the energy (Parseval); the comb covers [0.05 Hz, f_N] in four bands.
  EXPECT_NEAR(r.spectra[0].bands[0]->bands[0].fraction, 1.0, 1e-12);
  EXPECT_LT(r.spectra[0].bands[0]->bands[1].fraction, 1.0);
  ASSERT_TRUE(r.spectra[0].comb[0].has_value());
  EXPECT_EQ(r.spectra[0].comb[0]->bands.size(), 4u);
  EXPECT_DOUBLE_EQ(r.spectra[0].comb[0]->bands.back().band.hi_hz, 500.0);
  fs::remove_all(dir);
}

TEST(Reproduce, ASpectrumNamingAMissingClaimIsBadDataAndLeavesNothing) {
  const fs::path dir = TempDir();
  fs::create_directories(dir / "data" / "studies");
  std::ofstream(dir / "data" / "studies" / "mine.toml")
      << kStudy << kSpectrumStudy << "claims = { t = { low = \"no_such_claim\" } }\n";
  std::ofstream(dir / "data" / "claims.toml")
      << "[[claim]]\nid = \"c\"\nwhere = \"here\"\nquantity = \"q\"\npublished = \"1\"\n"
         "expect = \"not-checkable\"\nreason = \"none\"\n";
  ReproduceOptions o;
  o.data_dir = (dir / "data").string();
  o.out_dir = (dir / "out").string();
  o.threads = 1;
  try {
    Reproduce(o);
    ADD_FAILURE() << "no error";
  } catch (const DataFileError& e) {
    EXPECT_NE(std::string(e.what()).find("mine.toml: spectrum 's': claims.t.low: no claim "
                                         "'no_such_claim'"),
              std::string::npos)
        << e.what();
  }
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "data");
  fs::remove_all(dir);
}

// User text never reaches a shell: a plot folder named like a shell injection is just a name.
TEST(Gnuplot, FolderNamesAreNotCommands) {
  const fs::path base = TempDir();
  const fs::path dir = base / "r';touch PWNED;'";
  fs::create_directories(dir);
  Plot p;
  p.file = "line";
  p.title = "t";
  p.series.push_back({"y = x", {0.0, 1.0}, {0.0, 1.0}, "lines"});
  const std::string err = RenderPlot(p, dir.string());
  EXPECT_FALSE(fs::exists(base / "PWNED"));
  EXPECT_FALSE(fs::exists("PWNED"));
  if (GnuplotAvailable()) {
    EXPECT_EQ(err, "");
    EXPECT_TRUE(fs::exists(dir / "line.svg"));
  }
  fs::remove_all(base);
}

TEST(Process, ReportsWhyAProgramDidNotRunOrFailed) {
  EXPECT_TRUE(RunProcess({"true"}).ok());
  const ProcessResult f = RunProcess({"false"});
  EXPECT_TRUE(f.started);
  EXPECT_EQ(f.exit_status, 1);
  const ProcessResult missing = RunProcess({"obsverify-no-such-program"});
  EXPECT_FALSE(missing.started);
  EXPECT_NE(missing.error.find("cannot run obsverify-no-such-program"), std::string::npos)
      << missing.error;
  const ProcessResult nodir = RunProcess({"true"}, "/nonexistent/obsverify");
  EXPECT_FALSE(nodir.started);
  EXPECT_NE(nodir.error.find("cannot enter /nonexistent/obsverify"), std::string::npos);
  // Arguments are passed as they are, spaces and quotes included.
  const fs::path dir = TempDir();
  EXPECT_TRUE(
      RunProcess({"sh", "-c", "printf '%s' \"$1\"", "sh", "a b';c"}, dir.string(), "out.txt").ok());
  std::ifstream in(dir / "out.txt");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "a b';c");
  fs::remove_all(dir);
}

// A [[sweep_plot]] becomes a section (its heading and paragraph from the study file) and a
// plot whose series are the runs' metric against their step; a value a log axis cannot show is
// left out and counted in the caption.
TEST(Reproduce, SweepPlotRendersASectionAndSaysWhatItLeftOut) {
  const fs::path dir = TempDir();
  fs::create_directories(dir / "data" / "studies");
  std::ofstream(dir / "data" / "studies" / "mine.toml") << R"([study]
id = "mine"
[defaults]
scheme = "sta-bl"
T = 1
eo_0 = 1e-3
roundoff = false
[[run]]
id = "a"
dt = 1e-3
[[run]]
id = "b"
dt = 5e-4
[[run]]
id = "c"
scheme = "ii"
dt = 1e-3
[[sweep_plot]]
id = "p"
x = "dt"
y = "eo_sup"
series = [["a", "b"], ["c"]]
labels = ["b.l.", "I&I"]
reference = "b"
section = "Sweep section"
description = "Why the sweep."
caption = "Cap."
)";
  std::ofstream(dir / "data" / "claims.toml")
      << "[[claim]]\nid = \"c\"\nwhere = \"here\"\nquantity = \"q\"\npublished = \"1\"\n"
         "expect = \"not-checkable\"\nreason = \"none\"\n";
  ReproduceOptions o;
  o.data_dir = (dir / "data").string();
  o.out_dir = (dir / "out").string();
  o.threads = 1;
  Reproduce(o);
  std::ifstream in(dir / "out" / "report.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("## Sweep section"), std::string::npos) << md;
  EXPECT_NE(md.find("Why the sweep."), std::string::npos);
  // The I&I has no eo: its point is left out, and the caption says so.
  EXPECT_NE(md.find("Cap. 1 point(s) not shown"), std::string::npos) << md;
  if (GnuplotAvailable()) {
    std::ifstream svg(dir / "out" / "plots" / "p.svg");
    const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("b.l."), std::string::npos);
  }
  fs::remove_all(dir);
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

constexpr const char* kDepartureStudy = R"([study]
id = "mine"
[defaults]
scheme = "sta-bl"
T = 1
dt = 1e-3
roundoff = false
[[run]]
id = "r"
L = 15
[[departure_sweep]]
id = "d"
run = "r"
points = 4
fit_from = 0.2
)";

// A run on eo = 0 with a departure sweep and an explain group gets the section "When round-off
// strikes": a plot of its published figure against t_d, the chattering table and the joint
// explanation (the published ISE is the nominal run's to three digits, so a departure late in
// the run reproduces it and its window is shaded on the plot).
TEST(Reproduce, DepartureSectionPlotsTheSweepsAndExplainsTheGroups) {
  const fs::path dir = TempDir();
  const fs::path studies = dir / "data" / "studies";
  fs::create_directories(studies);
  std::ofstream(studies / "mine.toml") << kDepartureStudy;
  const Study st = LoadStudy((studies / "mine.toml").string());
  const StudyRun& run = st.runs.at(0);
  const SimulationResult nominal = Simulate(run.config, run.options);
  ASSERT_TRUE(nominal.ok());
  const std::string ise = fmt::format("{:.3g}", nominal.metrics.ise);
  std::ofstream(studies / "mine.toml", std::ios::app)
      << "[[run]]\nid = \"p\"\nL = 15\npublished = { ise = \"" << ise << "\" }\n"
      << "[[departure_sweep]]\nid = \"dp\"\nrun = \"p\"\npoints = 4\nfit_from = 0.2\n";
  std::ofstream(dir / "data" / "claims.toml")
      << "[[claim]]\nid = \"g_ise\"\nwhere = \"here\"\nquantity = \"ISE\"\npublished = \"" << ise
      << "\"\nref = \"mine/p.ise\"\nexplain_group = \"g\"\n"
      << "[[claim]]\nid = \"bad\"\nwhere = \"here\"\nquantity = \"q\"\npublished = \"1\"\n"
         "expect = \"not-checkable\"\nreason = \"none\"\nexplain_group = \"h\"\n";
  ReproduceOptions o;
  o.data_dir = (dir / "data").string();
  o.out_dir = (dir / "out").string();
  o.threads = 1;
  Reproduce(o);
  for (const char* name : {"report.md", "report.html"}) {
    const std::string text = ReadText(dir / "out" / name);
    EXPECT_NE(text.find("When round-off strikes"), std::string::npos) << name;
    EXPECT_NE(text.find("Chattering power"), std::string::npos) << name;
    EXPECT_NE(text.find("Joint explanations"), std::string::npos) << name;
    EXPECT_NE(text.find("2 explain group(s): 1 explained by one departure, 0 not explained by "
                        "any single departure, 1 not searched"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("explained by one departure at t_d in ["), std::string::npos) << name;
    EXPECT_NE(text.find("not searched: claim "), std::string::npos) << name;
  }
  const std::string md = ReadText(dir / "out" / "report.md");
  // Both sweeps are in the chattering table; only the run with a published figure is plotted.
  EXPECT_NE(md.find("| mine/d | sta-bl |"), std::string::npos) << md;
  EXPECT_NE(md.find("| mine/dp | sta-bl |"), std::string::npos) << md;
  const std::size_t row = md.find("| g | g_ise | mine/p | explained by one departure at t_d in [");
  ASSERT_NE(row, std::string::npos) << md;
  const std::string line = md.substr(row, md.find('\n', row) - row);
  // The members computed and the resolution reached (a number of seconds, at least one step).
  EXPECT_TRUE(std::regex_search(line, std::regex(R"(\| [0-9]+ \| 0\.[0-9]+ \| xh2)"))) << line;
  EXPECT_NE(md.find("g_ise published " + ise), std::string::npos) << md;
  const fs::path plots = dir / "out" / "plots";
  EXPECT_FALSE(fs::exists(plots / "departure_mine_d_ise.gp"));
  const std::string script = ReadText(plots / "departure_mine_dp_ise.gp");
  EXPECT_NE(script.find("set object 1 rect from "), std::string::npos) << script;
  EXPECT_NE(script.find("'paper " + ise + "'"), std::string::npos) << script;
  EXPECT_NE(script.find("'xh2+1e-15'"), std::string::npos) << script;
  if (GnuplotAvailable()) {
    // A figure is listed only when gnuplot rendered it, shaded window included.
    EXPECT_NE(md.find("](plots/departure_mine_dp_ise.svg)"), std::string::npos) << md;
  }
  fs::remove_all(dir);
}

constexpr const char* kSmallStudy = R"([study]
id = "mine"
[defaults]
scheme = "sta-bl"
T = 0.1
dt = 1e-3
roundoff = false
[[run]]
id = "a"
)";

constexpr const char* kOneClaim =
    "[[claim]]\nid = \"c\"\nwhere = \"here\"\nquantity = \"q\"\npublished = \"1\"\n"
    "expect = \"not-checkable\"\nreason = \"none\"\n";

// Writes a data folder of one small study and a claims file beginning with `header`, and
// reproduces it into dir/out.
void ReproduceSmallProject(const fs::path& dir, const std::string& header) {
  fs::create_directories(dir / "data" / "studies");
  std::ofstream(dir / "data" / "studies" / "mine.toml") << kSmallStudy;
  std::ofstream(dir / "data" / "claims.toml") << header << kOneClaim;
  ReproduceOptions o;
  o.data_dir = (dir / "data").string();
  o.out_dir = (dir / "out").string();
  o.threads = 1;
  Reproduce(o);
}

// What only the paper's report says: its title, its name, its notes on the I&I and STA
// figures, its hardware section and the path of its claims file.
constexpr const char* kPaperProse[] = {"the paper's tables recomputed",
                                       "A Fair Comparison of Sliding-Mode",
                                       "Why the I&amp;I figures differ",
                                       "Why the I&I figures differ",
                                       "Why the exact start",
                                       "Hardware (Section 9)",
                                       "data/claims.toml",
                                       "Explicit Euler throughout"};

// A claims file with a title is a project of its own: its report carries that title, the
// description and the tolerance rule, and none of the paper's prose.
TEST(Reproduce, AProjectWithATitleGetsItsOwnReportWithoutThePapersProse) {
  const fs::path dir = TempDir();
  ReproduceSmallProject(dir,
                        "title = \"A cart & its observer\"\n"
                        "description = \"Figures of the cart, measured here.\"\n");
  const std::string md = ReadText(dir / "out" / "report.md");
  const std::string html = ReadText(dir / "out" / "report.html");
  EXPECT_EQ(md.rfind("# obsverify: A cart & its observer\n\nFigures of the cart, measured here.\n\n"
                     "Every claim's published value beside ours, the deviation, and a verdict by "
                     "the tolerance rule of one unit in the last printed digit",
                     0),
            0U)
      << md;
  EXPECT_NE(html.find("<title>obsverify: A cart &amp; its observer</title>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<p>Figures of the cart, measured here.</p>"), std::string::npos);
  for (const std::string* text : {&md, &html}) {
    EXPECT_NE(text->find("Verdicts are measured on every run; nothing is hard-coded."),
              std::string::npos);
    EXPECT_NE(text->find("Every claim with its verdict (claims.toml)"), std::string::npos) << *text;
    for (const char* paper : kPaperProse) EXPECT_EQ(text->find(paper), std::string::npos) << paper;
  }
  fs::remove_all(dir);
}

// The cart project of examples/own_model names itself in its claims file.
TEST(Reproduce, TheCartExampleIsReportedUnderItsOwnTitle) {
  const fs::path dir = TempDir();
  ReproduceOptions o;
  o.data_dir = OBSVERIFY_SOURCE_DIR "/examples/own_model";
  o.out_dir = (dir / "out").string();
  o.threads = 1;
  Reproduce(o);
  const std::string md = ReadText(dir / "out" / "report.md");
  EXPECT_EQ(md.rfind("# obsverify: Sliding-mode velocity observer of a cart with Coulomb "
                     "friction\n\n",
                     0),
            0U)
      << md;
  for (const char* paper : kPaperProse) EXPECT_EQ(md.find(paper), std::string::npos) << paper;
  fs::remove_all(dir);
}

// The description is optional; the generic intro stays.
TEST(Reproduce, AProjectWithATitleAndNoDescriptionStartsWithTheToleranceRule) {
  const fs::path dir = TempDir();
  ReproduceSmallProject(dir, "title = \"Cart\"\n");
  const std::string md = ReadText(dir / "out" / "report.md");
  EXPECT_EQ(md.rfind("# obsverify: Cart\n\nEvery claim's published value beside ours", 0), 0U)
      << md;
  fs::remove_all(dir);
}

// Without a title the report is the paper's, prose and all.
TEST(Reproduce, AClaimsFileWithoutATitleKeepsThePapersReport) {
  const fs::path dir = TempDir();
  ReproduceSmallProject(dir, "");
  const std::string md = ReadText(dir / "out" / "report.md");
  EXPECT_EQ(md.rfind("# obsverify: the paper's tables recomputed\n\nRe-computation of every table "
                     "of \"A Fair Comparison of Sliding-Mode and Immersion-and-Invariance "
                     "Observers\" with obsverify",
                     0),
            0U)
      << md;
  for (const char* paper :
       {"Why the I&I figures differ", "Why the exact start", "Explicit Euler throughout",
        "## Hardware (Section 9)", "Every claim with its verdict (data/claims.toml)"})
    EXPECT_NE(md.find(paper), std::string::npos) << paper;
  fs::remove_all(dir);
}

// The two header keys are strict like every key of a data file: the error names the file and
// the line, and nothing is written.
TEST(Reproduce, RefusesABadTitleOrDescriptionNamingTheLine) {
  const std::pair<std::string, std::string> cases[] = {
      {"title = 3\n", "claims.toml:1: top level: 'title' must be a string"},
      {"title = [\"a\"]\n", "claims.toml:1: top level: 'title' must be a string"},
      {"title = \"T\"\ndescription = 1.5\n",
       "claims.toml:2: top level: 'description' must be a string"},
      {"title = \"a\\u0007b\"\n",
       "claims.toml:1: top level: 'title' holds the control character U+0007"},
      {"title = \"T\"\ndescription = \"a\\nb\"\n",
       "claims.toml:2: top level: 'description' holds the control character U+000A"},
      {"title = \"\"\n", "claims.toml:1: top level: 'title' is empty"},
      {"\ndescription = \"D\"\n", "claims.toml:2: top level: 'description' without a 'title'"},
  };
  for (const auto& [header, expected] : cases) {
    const fs::path dir = TempDir();
    try {
      ReproduceSmallProject(dir, header);
      ADD_FAILURE() << "accepted: " << header;
    } catch (const DataFileError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "out" / "report.md")) << header;
    fs::remove_all(dir);
  }
}

// Runs of two schemes and two solvers at two steps, a run identical to the reference (a
// relative error of exactly 0), an I&I run that diverges (no value) and, for every run and
// metric, the derived row the matrix must agree with.
std::string MatrixStudy() {
  std::string text = R"([study]
id = "mine"
[defaults]
T = 1
kp = 1600
kv = 1100
L = 15
xh2_0 = 2
roundoff = false
[[run]]
id = "ref"
scheme = "sta-sign"
dt = 1e-4
[[run]]
id = "sign_1"
scheme = "sta-sign"
dt = 1e-3
[[run]]
id = "sign_05"
scheme = "sta-sign"
dt = 5e-4
[[run]]
id = "sign_01"
scheme = "sta-sign"
dt = 1e-4
[[run]]
id = "bl_1"
scheme = "sta-bl"
dt = 1e-3
[[run]]
id = "bl_s05"
scheme = "sta-bl"
solver = "sampled"
dt = 5e-4
[[run]]
id = "ii_1"
scheme = "ii"
k1 = 1e4
dt = 1e-3
[[matrix]]
id = "m"
section = "Errors"
title = "Against the fine step"
reference = "ref"
runs = ["sign_1", "bl_1", "sign_05", "bl_s05", "ii_1", "sign_01"]
metrics = ["ise", "isc"]
[[matrix]]
id = "m2"
section = "Errors"
reference = "sign_01"
runs = ["bl_1"]
metrics = ["u_tv"]
)";
  for (const char* run : {"sign_1", "sign_05", "sign_01", "bl_1", "bl_s05", "ii_1"})
    for (const char* m : {"ise", "isc"})
      text += fmt::format(
          "[[derived]]\nid = \"{0}_{1}\"\nexpr = \"[mine/{0}.{1}] / [mine/ref.{1}] - 1\"\n", run,
          m);
  return text;
}

const DerivedOutcome* DerivedOf(const StudyResults& r, const std::string& id) {
  for (std::size_t i = 0; i < r.study->derived.size(); ++i)
    if (r.study->derived[i].id == id) return &r.derived[i];
  return nullptr;
}

TEST(MatrixSection, CellsAreTheRelativeErrorsOfTheDerivedRows) {
  const fs::path dir = TempDir();
  std::ofstream(dir / "mine.toml") << MatrixStudy();
  const std::vector<Study> studies{LoadStudy((dir / "mine.toml").string())};
  const StudySet set = StudySet::Run(studies, RunnerOptions{1, false});
  const StudyResults& r = set.results()[0];
  const MatrixSpec& spec = studies[0].matrices[0];
  const RelativeErrorMatrix x = ComputeMatrix(r, spec);
  EXPECT_EQ(x.rows, (std::vector<std::string>{"STA + sign, euler", "STA + b.l., euler",
                                              "STA + b.l., sampled", "I&I, euler"}));
  const ReportTable t = MatrixTable(r, spec);
  EXPECT_EQ(t.caption, "Against the fine step");
  EXPECT_EQ(t.csv, "m.csv");
  EXPECT_EQ(t.legend, kMatrixLegend);
  EXPECT_EQ(t.header, (std::vector<std::string>{
                          "scheme, solver", "ISE, h = 0.001", "ISE, h = 0.0005", "ISE, h = 0.0001",
                          "ISC, h = 0.001", "ISC, h = 0.0005", "ISC, h = 0.0001"}));
  ASSERT_EQ(t.rows.size(), 4u);
  ASSERT_EQ(t.meta.size(), 4u);
  int compared = 0;
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    ASSERT_EQ(t.rows[row].size(), 7u);
    EXPECT_EQ(t.rows[row][0], x.rows[row]);
    ASSERT_EQ(t.meta[row].styles.size(), 6u);  // one per cell
    for (std::size_t c = 0; c < 6; ++c) {
      const std::size_t cell = row * 6 + c;
      EXPECT_EQ(t.meta[row].styles[c].first, static_cast<int>(c + 1));
      EXPECT_EQ(t.meta[row].styles[c].second, MatrixCellStyle(x.values[cell]));
      EXPECT_EQ(t.rows[row][c + 1], MatrixCellText(x.values[cell]));
      if (x.runs[cell].empty()) {
        EXPECT_EQ(t.rows[row][c + 1], "-") << row << "," << c;
        continue;
      }
      const DerivedOutcome* d = DerivedOf(r, x.runs[cell] + "_" + x.columns[c].metric);
      ASSERT_NE(d, nullptr) << x.runs[cell];
      ASSERT_EQ(x.values[cell].has_value(), d->value.has_value()) << x.runs[cell];
      if (d->value) {
        EXPECT_EQ(*x.values[cell], *d->value) << x.runs[cell];
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, 12);  // six runs, two metrics
  // The pair (b.l., euler, 0.0005) has no run; the diverged I&I has no value; sign at 1e-4 is
  // the reference's configuration.
  EXPECT_EQ(t.rows[1][2], "-");
  EXPECT_EQ(t.rows[3][1], "-");
  EXPECT_EQ(t.meta[3].styles[0].second, "background:#cccccc");
  EXPECT_EQ(t.rows[0][3], "0");
  EXPECT_EQ(t.rows[0][6], "0");
  EXPECT_EQ(t.meta[0].styles[2].second, "background:#ffffff;white-space:nowrap");
  EXPECT_TRUE(std::regex_match(t.rows[0][1], std::regex(R"([+-]\d\.\de[+-]\d\d)"))) << t.rows[0][1];

  // Both matrices share their section's one level-3 heading.
  ReportContext ctx;
  MatrixEntries(ctx, r);
  ASSERT_EQ(ctx.doc.blocks().size(), 3u);
  EXPECT_EQ(ctx.doc.blocks()[0].kind, ReportBlock::Kind::kHeading);
  EXPECT_EQ(ctx.doc.blocks()[0].level, 3);
  EXPECT_EQ(ctx.doc.blocks()[0].text, "Errors");
  EXPECT_EQ(ctx.doc.blocks()[2].table.csv, "m2.csv");
  EXPECT_EQ(ctx.doc.blocks()[2].table.caption, "Relative error against sign_01");
  fs::remove_all(dir);
}

double Lightness(const Rgb& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

TEST(MatrixColour, ZeroIsWhiteTheSignIsTheHueAndTheDepthGrowsWithTheMagnitude) {
  const Rgb white{255, 255, 255};
  const auto same = [](const Rgb& a, const Rgb& b) {
    return a.r == b.r && a.g == b.g && a.b == b.b;
  };
  EXPECT_TRUE(same(DivergingColour(0), white));
  EXPECT_TRUE(same(DivergingColour(1e-6), white));
  EXPECT_TRUE(same(DivergingColour(-1e-9), white));
  EXPECT_TRUE(same(DivergingColour(5), DivergingColour(1)));
  for (double m : {1e-5, 1e-3, 0.1, 1.0}) {
    const Rgb pos = DivergingColour(m), neg = DivergingColour(-m);
    EXPECT_GT(pos.r, pos.b) << m;
    EXPECT_GT(neg.b, neg.r) << m;
  }
  for (double sign : {1.0, -1.0}) {
    double last = Lightness(white);
    for (double e = -7; e <= 1; e += 0.125) {
      const double l = Lightness(DivergingColour(sign * std::pow(10, e)));
      EXPECT_LE(l, last) << sign << " 1e" << e;
      if (e > -6 && e <= 0) {
        EXPECT_LT(l, last) << sign << " 1e" << e;
      }
      last = l;
    }
  }
  EXPECT_EQ(MatrixCellText(std::nullopt), "-");
  EXPECT_EQ(MatrixCellText(0.0), "0");
  EXPECT_EQ(MatrixCellText(1.234e-3), "+1.2e-03");
  EXPECT_EQ(MatrixCellText(-0.05), "-5.0e-02");
  EXPECT_EQ(MatrixCellStyle(std::nullopt), "background:#cccccc");
  // Dark text on the light cells, white on the darkest.
  EXPECT_EQ(MatrixCellStyle(1e-4).find("color:#fff"), std::string::npos);
  EXPECT_NE(MatrixCellStyle(0.5).find(";color:#fff"), std::string::npos);
  EXPECT_NE(MatrixCellStyle(-0.5).find(";color:#fff"), std::string::npos);
}

// A small check that `svg` is well-formed: every tag closed in order, no stray '<' or '&'.
bool WellFormed(const std::string& svg) {
  std::vector<std::string> open;
  for (std::size_t i = 0; i < svg.size(); ++i) {
    if (svg[i] == '&') {
      const std::size_t semi = svg.find(';', i);
      if (semi == std::string::npos || semi - i > 6) return false;
    }
    if (svg[i] != '<') continue;
    const std::size_t end = svg.find('>', i);
    if (end == std::string::npos) return false;
    std::string tag = svg.substr(i + 1, end - i - 1);
    if (tag.find('<') != std::string::npos) return false;
    i = end;
    if (tag.starts_with("/")) {
      if (open.empty() || open.back() != tag.substr(1)) return false;
      open.pop_back();
    } else if (!tag.ends_with("/")) {
      open.push_back(tag.substr(0, tag.find(' ')));
    }
  }
  return open.empty();
}

// The 'M' commands of the path of class `cls`: one per tick.
int Ticks(const std::string& svg, const std::string& cls) {
  const std::size_t at = svg.find("class=\"" + cls + "\"");
  if (at == std::string::npos) return 0;
  const std::size_t d = svg.find(" d=\"", at) + 4;
  const std::string path = svg.substr(d, svg.find('"', d) - d);
  return static_cast<int>(std::count(path.begin(), path.end(), 'M'));
}

TEST(RoundoffStrip, OneTickPerMemberTheExactRunAndThePaperInRange) {
  Strip s;
  s.members = {1.0, 4.0, 2.0, 3.0};
  s.exact = 2.5;
  s.paper = 3.5;
  s.paper_text = "3.5";
  const std::string svg = StripSvg(s);
  EXPECT_TRUE(WellFormed(svg)) << svg;
  EXPECT_TRUE(svg.starts_with("<svg class=\"strip\" width=\"160\" height=\"18\"")) << svg;
  EXPECT_EQ(Ticks(svg, "members"), 4) << svg;
  EXPECT_NE(svg.find("<title>4 members: 1 .. 4; exact run 2.5; paper 3.5</title>"),
            std::string::npos)
      << svg;
  EXPECT_NE(svg.find("class=\"exact\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"paper\""), std::string::npos);
  EXPECT_EQ(svg.find("paper-arrow"), std::string::npos);
  // The ends of the axis are the extreme members: x = 6 and x = 154.
  EXPECT_NE(svg.find("M6 13v4"), std::string::npos) << svg;
  EXPECT_NE(svg.find("M154 13v4"), std::string::npos) << svg;
  // Members on one half pixel share a tick, taller than a single member's.
  s.members = {1.0, 1.0, 1.0, 4.0};
  const std::string merged = StripSvg(s);
  EXPECT_EQ(Ticks(merged, "members"), 2) << merged;
  EXPECT_NE(merged.find("M154 13v4"), std::string::npos) << merged;
  EXPECT_EQ(merged.find("M6 13v4"), std::string::npos) << merged;
  // A tight ensemble is a clump in the middle: the axis is at least 1e-4 of the value wide.
  s.members = {1.0, 1.0 + 1e-9, 1.0 + 2e-9};
  s.exact = 1.0;
  s.paper = 1.00003;
  s.paper_text = "1.00003";
  const StripAxis tight = StripRange(s);
  EXPECT_NEAR(tight.hi - tight.lo, 1e-4, 1e-12);
  EXPECT_EQ(tight.paper_side, 0);
  const std::string clump = StripSvg(s);
  EXPECT_EQ(Ticks(clump, "members"), 1) << clump;
  EXPECT_NE(clump.find("d=\"M80 5v12\""), std::string::npos) << clump;  // all three, full height
  EXPECT_NE(clump.find("class=\"paper\" stroke=\"#e66101\" stroke-width=\"1.5\" d=\"M124.5 0v18\""),
            std::string::npos)
      << clump;
  // Nothing to draw: no SVG.
  EXPECT_EQ(StripSvg(Strip{}), "");
}

TEST(RoundoffStrip, APaperValueFarOutsideIsAnArrowAtThatEdge) {
  Strip s;
  s.members = {1.0, 2.0, 3.0};
  s.exact = 2.0;
  s.paper = 100;
  s.paper_text = "100";
  EXPECT_EQ(StripRange(s).paper_side, 1);
  EXPECT_EQ(StripRange(s).hi, 3.0);
  std::string svg = StripSvg(s);
  EXPECT_TRUE(WellFormed(svg)) << svg;
  EXPECT_NE(svg.find("class=\"paper-arrow\" fill=\"#e66101\" d=\"M160 9l-6-4v8z\""),
            std::string::npos)
      << svg;
  EXPECT_EQ(svg.find("class=\"paper\""), std::string::npos);
  s.paper = -100;
  EXPECT_EQ(StripRange(s).paper_side, -1);
  EXPECT_NE(StripSvg(s).find("d=\"M0 9l6-4v8z\""), std::string::npos);
  // Within one spread of the members the paper widens the axis instead.
  s.paper = 4.5;
  const StripAxis a = StripRange(s);
  EXPECT_EQ(a.paper_side, 0);
  EXPECT_EQ(a.hi, 4.5);
  EXPECT_NE(StripSvg(s).find("d=\"M154 0v18\""), std::string::npos) << StripSvg(s);
  // The paper's printed text is the one piece of data-file text: escaped.
  s.paper.reset();
  s.paper_text = "<0.5 & \"x\"";
  svg = StripSvg(s);
  EXPECT_TRUE(WellFormed(svg)) << svg;
  EXPECT_NE(svg.find("paper &lt;0.5 &amp; &quot;x&quot;</title>"), std::string::npos) << svg;
}

constexpr const char* kEnsembleStudy = R"([study]
id = "mine"
[defaults]
T = 1
kp = 1600
kv = 1100
L = 15
[[run]]
id = "r"
scheme = "sta-sign"
dt = 1e-3
published = { ise = "0.0300", isc = "1e9" }
)";

// The page's round-off table is short (no modes) with a strip per figure; the CSV keeps the
// modes.
TEST(RoundoffStrip, TheRoundoffTableIsShortWithAStripPerFigure) {
  const fs::path dir = TempDir();
  std::ofstream(dir / "mine.toml") << kEnsembleStudy;
  const std::vector<Study> studies{LoadStudy((dir / "mine.toml").string())};
  const StudySet set = StudySet::Run(studies, RunnerOptions{1, false});
  const RunOutcome& o = set.results()[0].runs[0];
  ASSERT_TRUE(o.ensemble.has_value());
  int completed = 0;
  for (const SimulationResult& m : o.member_results) completed += m.ok() ? 1 : 0;
  ASSERT_GT(completed, 10);
  ReportContext ctx;
  ctx.studies = {&set.results()[0]};
  RoundoffSection(ctx);
  const ReportTable* t = nullptr;
  for (const ReportBlock& b : ctx.doc.blocks())
    if (b.kind == ReportBlock::Kind::kTable) t = &b.table;
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->header, (std::vector<std::string>{"run", "metric", "exact run", "class", "generic",
                                                 "paper", "strip"}));
  EXPECT_EQ(t->csv, "roundoff.csv");
  EXPECT_EQ(t->legend, kStripLegend);
  ASSERT_EQ(t->rows.size(), 3u);  // ise, itae, isc
  ASSERT_EQ(t->meta.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(t->meta[i].svgs.size(), 1u);
    EXPECT_EQ(t->meta[i].svgs[0].first, 6);
    const std::string& svg = t->meta[i].svgs[0].second;
    EXPECT_TRUE(WellFormed(svg)) << svg;
    EXPECT_NE(svg.find("<title>" + std::to_string(completed) + " members: "), std::string::npos);
    const int ticks = Ticks(svg, "members");
    EXPECT_GE(ticks, 1);
    EXPECT_LE(ticks, completed);
    EXPECT_NE(svg.find("class=\"exact\""), std::string::npos);
  }
  EXPECT_EQ(t->rows[0][5], "0.0300");
  EXPECT_EQ(t->rows[1][5], "");  // no published ITAE: no paper mark
  EXPECT_EQ(t->meta[1].svgs[0].second.find("paper"), std::string::npos);
  EXPECT_NE(t->meta[2].svgs[0].second.find("paper-arrow"), std::string::npos);  // 1e9: far out
  ASSERT_EQ(ctx.json_files.size(), 1u);
  EXPECT_EQ(ctx.json_files[0].first, "roundoff.csv");
  const std::string& csv = ctx.json_files[0].second;
  EXPECT_TRUE(csv.starts_with("run,metric,exact run,class,modes (fraction),generic,paper\n"))
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  fs::remove_all(dir);
}

// Through `reproduce`: the matrix gets its CSV, and tables/roundoff.csv is the one with the
// modes, not the page table's.
TEST(RoundoffStrip, ReproduceWritesTheMatrixAndTheFullRoundoffCsv) {
  const fs::path dir = TempDir();
  fs::create_directories(dir / "data" / "studies");
  std::ofstream(dir / "data" / "studies" / "mine.toml")
      << kEnsembleStudy
      << "[[run]]\nid = \"r2\"\nscheme = \"sta-bl\"\ndt = 5e-4\nroundoff = false\n"
         "[[matrix]]\nid = \"mine_m\"\nreference = \"r2\"\nruns = [\"r\"]\nmetrics = [\"ise\"]\n";
  std::ofstream(dir / "data" / "claims.toml")
      << "[[claim]]\nid = \"c\"\nwhere = \"here\"\nquantity = \"q\"\npublished = \"1\"\n"
         "expect = \"not-checkable\"\nreason = \"none\"\n";
  ReproduceOptions o;
  o.data_dir = (dir / "data").string();
  o.out_dir = (dir / "out").string();
  o.threads = 1;
  Reproduce(o);
  const std::string csv = ReadText(dir / "out" / "tables" / "roundoff.csv");
  EXPECT_TRUE(csv.starts_with("run,metric,exact run,class,modes (fraction),generic,paper\n"))
      << csv;
  const std::string matrix = ReadText(dir / "out" / "tables" / "mine_m.csv");
  EXPECT_TRUE(matrix.starts_with("\"scheme, solver\",\"ISE, h = 0.001\"\n\"STA + sign, euler\","))
      << matrix;
  const std::string md = ReadText(dir / "out" / "report.md");
  EXPECT_NE(md.find("| run | metric | exact run | class | generic | paper | strip |"),
            std::string::npos)
      << md;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace obsverify::reports
