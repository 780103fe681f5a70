#!/usr/bin/env python3
"""report_dom_check.py on hand-made pages: a good one passes, each fault of a bad one is named."""
import os
import subprocess
import sys
import tempfile
import unittest

CHECK = os.path.join(os.path.dirname(os.path.abspath(__file__)), "report_dom_check.py")

GOOD = """<!DOCTYPE html><html><head><title>t</title></head><body><h1>t</h1>
<nav id="toc"><ol><li><a href="#a">A</a><ol><li><a href="#a.1">A.1</a></li></ol></li>
<li><a href="#b">B</a></li></ol></nav>
<h2 id="a">A</h2><h3 id="a.1">A.1</h3>
<figure id="fig-p"><img src="plots/p.svg" alt="p"></figure>
<p><a href="?verdict=differs#claims">differs</a> <a href="tables/x.csv">csv</a></p>
<h2 id="b">B</h2>
<details><summary>long</summary><table id="claims"><tr><th>c</th></tr>
{rows}</table></details>
</body></html>
"""

BAD = """<!DOCTYPE html><html><head><title>t</title></head><body><h1>t</h1>
<nav id="toc"><ol><li><a href="#a">A</a></li><li><a href="#gone">gone</a></li></ol></nav>
<h2 id="a">A</h2><h2 id="a">A again</h2><h3 id="missed">Missed</h3>
<figure><img src="plots/absent.svg" alt="p"></figure>
<p><a href="#nowhere">x</a> <a href="https://example.org/x">y</a></p>
<table id="long"><tr><th>c</th></tr>
<tr id="claim-t1"><td>1</td></tr>
{rows}</table>
</body></html>
"""


class DomCheck(unittest.TestCase):
    def run_on(self, text, files=()):
        with tempfile.TemporaryDirectory() as d:
            for f in files:
                os.makedirs(os.path.join(d, os.path.dirname(f)), exist_ok=True)
                with open(os.path.join(d, f), "w") as out:
                    out.write("x")
            page = os.path.join(d, "report.html")
            with open(page, "w") as out:
                out.write(text)
            r = subprocess.run([sys.executable, CHECK, page], capture_output=True, text=True)
            return r.returncode, r.stdout

    def test_a_good_page_passes(self):
        rows = "".join(f'<tr id="claim-{i}" data-verdict="differs"><td>{i}</td></tr>\n'
                       for i in range(41))
        status, out = self.run_on(GOOD.format(rows=rows), ["plots/p.svg", "tables/x.csv"])
        self.assertEqual(status, 0, out)
        self.assertTrue(out.endswith(": ok\n"), out)

    def test_a_bad_page_fails_naming_every_problem(self):
        rows = "".join(f"<tr><td>{i}</td></tr>\n" for i in range(40))
        status, out = self.run_on(BAD.format(rows=rows))
        self.assertEqual(status, 1, out)
        for problem in ("duplicate id: a\n", "link to a missing id: #gone\n",
                        "link to a missing id: #nowhere\n",
                        "link to a missing file: plots/absent.svg\n",
                        "not a relative link: https://example.org/x\n",
                        "contents link heading a 1 times, not 2\n", "contents miss heading missed\n",
                        "contents link gone, not an h2 or h3\n",
                        "claim row without data-verdict: claim-t1\n",
                        "table long of 41 rows is not collapsed\n",
                        "URL in the page: https://example.org/x\n"):
            self.assertIn(problem, out)
        self.assertEqual(len(out.splitlines()), 11, out)

    def test_a_missing_file_beside_a_good_page_is_named(self):
        status, out = self.run_on(GOOD.format(rows=""), ["tables/x.csv"])
        self.assertEqual(status, 1, out)
        self.assertIn("link to a missing file: plots/p.svg\n", out)
        self.assertEqual(len(out.splitlines()), 1, out)


if __name__ == "__main__":
    unittest.main()
