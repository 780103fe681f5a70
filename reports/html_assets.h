// The report page's stylesheet and script, inlined into report.html so that the page needs no
// network and no file beside it other than its plots and tables (docs/report.md).
#pragma once

namespace obsverify::reports {

// Screen and print styles: verdict colours, the contents column on wide screens, the dashboard
// bar, collapsed tables and the filter form; under @media print no contents, no filters and
// every collapsed table open.
extern const char* const kReportCss;

// The filters of the tables with a <form class="filters"> (URL query in and out, rows hidden by
// the `hidden` attribute), and the opening of a collapsed table named by the location hash, by
// an active filter or by printing. Without it every row shows.
extern const char* const kReportScript;

}  // namespace obsverify::reports
