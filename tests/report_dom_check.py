#!/usr/bin/env python3
"""Checks a report.html as a reader's browser would find it (docs/report.md).

Usage: report_dom_check.py REPORT_HTML

Standard library only. One line per problem on stdout, exit 1 on any: ids unique; every "#x"
link (also "?query#x") names an id; every relative file link (plots/..., tables/...) exists
beside the page; the contents (<nav id="toc">) link every h2 and h3 exactly once, in order,
and nothing else; every claim row (<tr id="claim-...">) has a data-verdict; every table of
more than 40 rows sits inside a <details>; no http: or https: URL anywhere in the page.
"""
import html.parser
import os
import re
import sys
import urllib.parse

COLLAPSE_ROWS = 40
VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source",
        "track", "wbr"}


class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids = []
        self.links = []  # every href and src value
        self.headings = []  # ids of the h2 and h3 elements, in order
        self.toc = []  # hrefs inside the contents
        self.claims_without_verdict = []
        self.long_tables = []  # (id, rows) of long tables outside any <details>
        self.stack = []  # (tag, id) of the open elements
        self.tables = []  # [id, data rows, inside <details>] of the open tables
        self.row_counted = False

    def inside(self, tag, id_=None):
        return any(t == tag and (id_ is None or i == id_) for t, i in self.stack)

    def handle_starttag(self, tag, attrs):
        a = {k: (v if v is not None else "") for k, v in attrs}
        if "id" in a:
            self.ids.append(a["id"])
        self.links += [a[k] for k in ("href", "src") if k in a]
        if tag == "a" and "href" in a and self.inside("nav", "toc"):
            self.toc.append(a["href"])
        if tag in ("h2", "h3"):
            self.headings.append(a.get("id"))
        if tag == "tr":
            self.row_counted = False
            if a.get("id", "").startswith("claim-") and "data-verdict" not in a:
                self.claims_without_verdict.append(a["id"])
        if tag == "td" and self.tables and not self.row_counted:
            self.tables[-1][1] += 1
            self.row_counted = True
        if tag == "table":
            self.tables.append([a.get("id", "(no id)"), 0, self.inside("details")])
        if tag not in VOID:
            self.stack.append((tag, a.get("id")))

    def handle_endtag(self, tag):
        if tag == "table" and self.tables:
            table_id, rows, collapsed = self.tables.pop()
            if rows > COLLAPSE_ROWS and not collapsed:
                self.long_tables.append((table_id, rows))
        for k in range(len(self.stack) - 1, -1, -1):
            if self.stack[k][0] == tag:
                del self.stack[k:]
                break


def link_problems(page, folder):
    ids = set(page.ids)
    out = []
    for link in page.links:
        parts = urllib.parse.urlsplit(link)
        if parts.scheme or parts.netloc or link.startswith("/"):
            out.append(f"not a relative link: {link}")
            continue
        fragment = urllib.parse.unquote(parts.fragment)
        if parts.fragment and fragment not in ids:
            out.append(f"link to a missing id: {link}")
        if parts.path and not os.path.isfile(os.path.join(folder, urllib.parse.unquote(parts.path))):
            out.append(f"link to a missing file: {link}")
    return out


def toc_problems(page):
    out = []
    linked = [urllib.parse.unquote(h[1:]) if h.startswith("#") else h for h in page.toc]
    headings = [h for h in page.headings if h is not None]
    if len(headings) < len(page.headings):
        out.append(f"{len(page.headings) - len(headings)} h2/h3 headings without an id")
    for h in dict.fromkeys(headings):
        n, k = linked.count(h), headings.count(h)
        if n != k:
            out.append(f"contents link heading {h} {n} times, not {k}" if n else
                       f"contents miss heading {h}")
    for h in sorted(set(linked) - set(headings)):
        out.append(f"contents link {h}, not an h2 or h3")
    if not out and linked != headings:
        out.append("contents are not in the order of the headings")
    return out


def problems(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    page = Page()
    page.feed(text)
    page.close()
    out = [f"duplicate id: {i}" for i in sorted({i for i in page.ids if page.ids.count(i) > 1})]
    out += link_problems(page, os.path.dirname(os.path.abspath(path)))
    if not page.inside("nav", "toc") and "toc" not in page.ids:
        out.append("no contents (<nav id=\"toc\">)")
    out += toc_problems(page)
    out += [f"claim row without data-verdict: {i}" for i in page.claims_without_verdict]
    out += [f"table {i} of {n} rows is not collapsed" for i, n in page.long_tables]
    out += [f"URL in the page: {m}" for m in sorted(set(re.findall(r"https?:[^\s\"'<>]*", text)))]
    return out


def main(argv):
    if len(argv) != 2:
        print("usage: report_dom_check.py REPORT_HTML", file=sys.stderr)
        return 2
    found = problems(argv[1])
    for p in found:
        print(f"{argv[1]}: {p}")
    if not found:
        print(f"{argv[1]}: ok")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
