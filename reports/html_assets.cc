#include "reports/html_assets.h"

namespace obsverify::reports {

const char* const kReportCss = R"css(
body{font-family:Helvetica,Arial,sans-serif;max-width:1150px;margin:2em auto;padding:0 1em;color:#222;line-height:1.4}
table{border-collapse:collapse;margin:0.5em 0 1.5em;font-size:0.86em}
th,td{border:1px solid #ccc;padding:3px 7px;text-align:left;vertical-align:top}
th{background:#f0f0f0}
.ok{background:#dff3df}.bad{background:#f8dcdc}.na{background:#eeeeee;color:#555}
.gen{background:#e3ecf8}.real{background:#f6ecd0}
caption{text-align:left;font-weight:bold;padding:4px 0}
figure{margin:1em 0 2em}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:0.9em;color:#444}
.csv,.legend{font-size:0.8em}
td svg{vertical-align:middle;margin-left:4px}
:target{outline:2px solid #e08a00}
nav#toc{font-size:0.9em;border:1px solid #ddd;background:#fafafa;padding:0.5em 1em;margin:1em 0}
nav#toc ol{margin:0.2em 0;padding-left:1.4em}
nav#toc .toc-title{font-weight:bold;margin:0.2em 0}
@media (min-width:1400px){
body{margin-left:330px}
nav#toc{position:fixed;top:0;left:0;bottom:0;width:280px;margin:0;overflow-y:auto;border-width:0 1px 0 0}
}
.dashboard .bar{display:flex;height:2em;border:1px solid #bbb;margin:0.5em 0}
.dashboard .bar a{display:block;overflow:hidden;white-space:nowrap;text-align:center;line-height:2em;color:#222;text-decoration:none;font-size:0.85em}
.dashboard .bar a.ok{background:#8fd18f}.dashboard .bar a.bad{background:#e58b8b}
.dashboard .bar a.na{background:#c8c8c8}.dashboard .bar a.gen{background:#9db9e3}
.dashboard .bar a.real{background:#e6c66e}
.dashboard .parts{list-style:none;padding:0;margin:0 0 1em;font-size:0.9em}
.dashboard .parts li{display:inline-block;margin-right:1.2em}
.dashboard .sw{display:inline-block;width:0.9em;height:0.9em;margin-right:0.3em;border:1px solid #999;vertical-align:-0.1em}
.findings li{margin-bottom:0.4em}
.findings .evidence{font-size:0.85em}
details{margin:0.5em 0 1.5em}
summary{cursor:pointer;font-weight:bold;padding:4px 0}
summary .csv{font-weight:normal}
form.filters{margin:0.5em 0;font-size:0.9em}
form.filters label{margin-right:1em}
form.filters select{max-width:14em}
form.filters output{white-space:nowrap}
@media print{
body{margin:0;max-width:none;font-size:10pt}
nav#toc,form.filters{display:none}
*{position:static!important}
a{color:inherit;text-decoration:none}
table{break-inside:auto}
tr,figure,img,.dashboard{break-inside:avoid}
thead{display:table-header-group}
h2,h3,caption,summary{break-after:avoid}
details>summary{list-style:none}
}
@media print{details::details-content{content-visibility:visible;display:contents}}
)css";

const char* const kReportScript = R"js(
(function () {
  'use strict';
  // Open every <details> around el (a collapsed table holding a linked row or a filtered table).
  function openAround(el) {
    for (let d = el.closest('details'); d; d = d.parentElement.closest('details')) d.open = true;
  }
  function openHash() {
    const id = decodeURIComponent(location.hash.slice(1));
    const el = id && document.getElementById(id);
    if (!el) return;
    const closed = el.closest('details:not([open])');
    openAround(el);
    if (closed) el.scrollIntoView();
  }
  function apply(form) {
    const table = document.getElementById(form.dataset.table);
    const selects = Array.from(form.querySelectorAll('select')).filter((s) => s.value !== '');
    const q = form.elements.q.value.trim().toLowerCase();
    const rows = table.tBodies[0].rows;
    let shown = 0;
    for (const tr of rows) {
      const match = (!q || tr.textContent.toLowerCase().includes(q)) &&
          selects.every((s) => tr.getAttribute('data-' + s.name) === s.value);
      tr.hidden = !match;
      shown += match;
    }
    form.querySelector('output').textContent = 'showing ' + shown + ' of ' + rows.length;
    if (q || selects.length) openAround(table);
  }
  function remember(form) {
    const p = new URLSearchParams(location.search);
    for (const c of form.querySelectorAll('select,input')) {
      if (c.value.trim() !== '') p.set(c.name, c.value.trim());
      else p.delete(c.name);
    }
    const s = p.toString();
    history.replaceState(null, '', (s ? '?' + s : location.pathname) + location.hash);
  }
  const query = new URLSearchParams(location.search);
  for (const form of document.querySelectorAll('form.filters')) {
    for (const c of form.querySelectorAll('select,input')) {
      const v = query.get(c.name);
      if (v === null) continue;
      // A value that is not among a select's options leaves it at "all".
      if (c.tagName === 'INPUT' || Array.from(c.options).some((o) => o.value === v)) c.value = v;
    }
    form.hidden = false;
    form.addEventListener('submit', (e) => e.preventDefault());
    form.addEventListener('input', () => { apply(form); remember(form); });
    apply(form);
  }
  openHash();
  window.addEventListener('hashchange', openHash);
  window.addEventListener('beforeprint', () => {
    for (const d of document.querySelectorAll('details')) d.open = true;
  });
})();
)js";

}  // namespace obsverify::reports
