#!/usr/bin/env python3
"""The paper's report in a real browser (docs/report.md), where Debian's chromium is installed.

Usage: report_browser_check.py REPORT_DIR SCREENSHOT_PNG

Opens REPORT_DIR/report.html?verdict=differs in headless chromium, dumps the DOM after the
page's script ran and checks that the visible claim rows are exactly the `differs` claims of
tables/claims.json and that their collapsed table was opened; then takes a 1400x1000
screenshot of the page and checks that it is a PNG of some substance. Exit 77 (skipped) when
neither chromium nor chromium-browser is on PATH. Programs run without a shell.
"""
import html.parser
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

SKIPPED = 77
MAX_LINES = 20  # problems printed; the rest are counted


class ClaimRows(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.rows = []  # (id, data-verdict, hidden, inside an open <details>)
        self.details = []  # open attribute of each enclosing <details>

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "details":
            self.details.append("open" in a)
        if tag == "tr" and a.get("id", "").startswith("claim-"):
            opened = all(self.details)  # no <details> around it: open too
            self.rows.append((a["id"], a.get("data-verdict"), "hidden" in a, opened))

    def handle_endtag(self, tag):
        if tag == "details" and self.details:
            self.details.pop()


def chromium(browser, profile, *args):
    cmd = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
           f"--user-data-dir={profile}", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300)


def check_filtered(browser, profile, page, expected):
    r = chromium(browser, profile, "--dump-dom", page.as_uri() + "?verdict=differs")
    if r.returncode != 0:
        return [f"chromium --dump-dom failed ({r.returncode}): {r.stderr.strip()[-300:]}"]
    parser = ClaimRows()
    parser.feed(r.stdout)
    visible = [row for row in parser.rows if not row[2]]
    out = [f"visible row {i} has data-verdict={v}" for i, v, _, _ in visible if v != "differs"]
    if not visible:
        out.append(f"no visible claim row (of {len(parser.rows)})")
    if len(visible) != expected:
        out.append(f"{len(visible)} visible claim rows, claims.json has {expected} differs")
    out += [f"row {i} is visible inside a closed <details>" for i, _, _, o in visible if not o]
    print(f"?verdict=differs: {len(visible)} of {len(parser.rows)} claim rows visible")
    return out


def check_screenshot(browser, profile, page, png):
    if os.path.exists(png):
        os.remove(png)
    r = chromium(browser, profile, f"--screenshot={png}", "--window-size=1400,1000",
                 "--hide-scrollbars", page.as_uri())
    if r.returncode != 0 or not os.path.isfile(png):
        return [f"chromium --screenshot made no {png} ({r.returncode}): {r.stderr.strip()[-300:]}"]
    with open(png, "rb") as f:
        data = f.read()
    out = []
    if not data.startswith(b"\x89PNG\r\n\x1a\n"):
        out.append(f"{png} is not a PNG")
    if len(data) <= 10 * 1024:
        out.append(f"{png} has only {len(data)} bytes")
    print(f"screenshot {png}: {len(data)} bytes")
    return out


def main(argv):
    if len(argv) != 3:
        print("usage: report_browser_check.py REPORT_DIR SCREENSHOT_PNG", file=sys.stderr)
        return 2
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if not browser:
        print("report_browser_check: skipped: neither chromium nor chromium-browser on PATH "
              "(apt-get install chromium)")
        return SKIPPED
    page = pathlib.Path(argv[1], "report.html").resolve()
    with open(pathlib.Path(argv[1], "tables", "claims.json"), encoding="utf-8") as f:
        expected = json.load(f)["summary"]["differs"]
    with tempfile.TemporaryDirectory() as profile:
        found = check_filtered(browser, profile, page, expected)
        found += check_screenshot(browser, profile, page, argv[2])
    for p in found[:MAX_LINES]:
        print(f"report_browser_check: {p}")
    if len(found) > MAX_LINES:
        print(f"report_browser_check: ... and {len(found) - MAX_LINES} more problems")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
