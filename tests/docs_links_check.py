#!/usr/bin/env python3
"""Check the relative links of the repository's Markdown documents.

Usage: docs_links_check.py ROOT
       docs_links_check.py --self-test

Reads ROOT/README.md, ROOT/CONTRIBUTING.md and ROOT/docs/*.md. For every Markdown link
[text](target), image ![alt](target) and reference definition [label]: target that is not an
http, https or mailto address, it checks that the target lies inside ROOT, that it exists
(relative to the linking file), and that a #anchor names a heading of the target Markdown file
(GitHub's slug of it) or an explicit <a id="..."> / <a name="...">. Code blocks and code spans
are not Markdown, so links inside them are not checked. Prints one line per problem,
"file:line: message", and exits 1 if there is any, 0 otherwise. --self-test runs it on a small
tree of known good and broken links and exits 0 when it reports exactly the broken ones.
"""

import os
import re
import sys
import urllib.parse

EXTERNAL_SCHEMES = ("http", "https", "mailto")
SCHEME_RE = re.compile(r"^([A-Za-z][A-Za-z0-9+.-]*):")
# [text](target "title"): the text may hold one level of brackets and span lines; the target
# may be written <in angle brackets>.
INLINE_LINK_RE = re.compile(
    r"!?\[((?:[^\[\]\\]|\\.|\[[^\[\]]*\])*)\]"
    r"\(\s*(<[^<>\n]*>|[^\s()<>]*(?:\([^\s()]*\)[^\s()<>]*)*)"
    r"(?:\s+(?:\"[^\"]*\"|'[^']*'|\([^()]*\)))?\s*\)"
)
REFERENCE_DEF_RE = re.compile(r"^ {0,3}\[([^\]]+)\]:\s*(<[^<>\n]*>|\S+)", re.MULTILINE)
LIST_ITEM_RE = re.compile(r"^ {0,3}(?:[-*+]|[0-9]{1,9}[.)])[ \t]+")
FENCE_RE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
ATX_HEADING_RE = re.compile(r"^ {0,3}(#{1,6})(?:[ \t]+(.*?))?(?:[ \t]+#+)?[ \t]*$")
SETEXT_RE = re.compile(r"^ {0,3}(=+|-+)[ \t]*$")
EXPLICIT_ANCHOR_RE = re.compile(r"<a\s+(?:[^>]*\s)?(?:id|name)\s*=\s*[\"']([^\"']+)[\"']", re.I)


def mask(text, start, end):
    """Blanks text[start:end], keeping newlines so that offsets and line numbers stay."""
    return text[:start] + re.sub(r"[^\n]", " ", text[start:end]) + text[end:]


def indent_of(line):
    return len(line.expandtabs(4)) - len(line.expandtabs(4).lstrip(" "))


def mask_indented_code(lines):
    """Blanks indented code blocks in place: lines indented by four more columns than the text
    they belong to (a list item's content, or the page), after a blank line."""
    content_indent = 0  # where the text of the innermost list item starts; 0 outside lists
    in_code = False
    previous_blank = True
    for i, line in enumerate(lines):
        if not line.strip():
            previous_blank = True
            continue
        indent = indent_of(line)
        if (in_code or previous_blank) and indent >= content_indent + 4:
            in_code = True
            lines[i] = " " * len(line)
            previous_blank = False
            continue
        in_code = False
        item = LIST_ITEM_RE.match(line.expandtabs(4))
        if item:
            content_indent = len(item.group(0))
        elif previous_blank and indent < content_indent:
            content_indent = 0 if indent < 2 else indent
        previous_blank = False


def mask_code(text):
    """Blanks fenced code blocks, code spans and HTML comments."""
    lines = text.split("\n")
    fence = None
    for i, line in enumerate(lines):
        m = FENCE_RE.match(line)
        if fence is None:
            if m:
                fence = m.group(1)
                lines[i] = " " * len(line)
        else:
            if m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence) \
                    and line.strip() == m.group(1):
                fence = None
            lines[i] = " " * len(line)
    mask_indented_code(lines)
    text = "\n".join(lines)
    for m in list(re.finditer(r"<!--.*?-->", text, re.S)):
        text = mask(text, m.start(), m.end())
    # A code span opens with a run of n backticks and closes at the next run of exactly n,
    # within its paragraph; an unmatched run is literal text.
    pos = 0
    while True:
        m = re.compile(r"`+").search(text, pos)
        if not m:
            break
        run = m.group(0)
        close = re.compile(r"(?<!`)" + run + r"(?!`)").search(text, m.end())
        paragraph_end = text.find("\n\n", m.end())
        if close and (paragraph_end < 0 or close.start() < paragraph_end):
            text = mask(text, m.start(), close.end())
            pos = close.end()
        else:
            pos = m.end()
    return text


def heading_text(raw):
    """The visible text of a heading's Markdown: link texts, no code ticks or emphasis stars."""
    raw = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", raw)
    raw = re.sub(r"<[^>]+>", "", raw)
    return raw.replace("`", "")


def slug(text):
    """GitHub's anchor of a heading: lower case, punctuation other than '-' and '_' removed,
    each space a '-'."""
    text = heading_text(text).strip().lower()
    text = "".join(c for c in text if c.isalnum() or c in "-_ ")
    return text.replace(" ", "-")


def anchors_of(path):
    """Every anchor a Markdown file defines: heading slugs (repeats get -1, -2, ...) and
    explicit <a id> / <a name>."""
    with open(path, encoding="utf-8") as f:
        original = f.read()
    text = mask_code(original)
    anchors = set(EXPLICIT_ANCHOR_RE.findall(text))
    seen = {}
    # Headings are found in the masked text (a '#' in a code block is none) and named by the
    # original one (a heading's code span is part of its slug).
    lines = text.split("\n")
    original_lines = original.split("\n")
    previous = ""
    for i, line in enumerate(lines):
        title = None
        if ATX_HEADING_RE.match(line):
            title = ATX_HEADING_RE.match(original_lines[i]).group(2) or ""
        elif SETEXT_RE.match(line) and previous.strip() and not previous.lstrip().startswith(
                ("-", "*", "+", "|", ">", "#")):
            title = original_lines[i - 1].strip()
        if title is not None:
            base = slug(title)
            count = seen.get(base, 0)
            seen[base] = count + 1
            anchors.add(base if count == 0 else f"{base}-{count}")
        previous = line
    return anchors


class Checker:
    def __init__(self, root):
        self.root = os.path.realpath(root)
        self.problems = []
        self.links = 0
        self.anchor_cache = {}

    def report(self, rel, line, message):
        self.problems.append(f"{rel}:{line}: {message}")

    def anchors(self, path):
        if path not in self.anchor_cache:
            self.anchor_cache[path] = anchors_of(path)
        return self.anchor_cache[path]

    def inside_root(self, path):
        return path == self.root or path.startswith(self.root + os.sep)

    def check_target(self, source, rel, line, target):
        if target.startswith("<") and target.endswith(">"):
            target = target[1:-1]
        scheme = SCHEME_RE.match(target)
        if scheme:
            if scheme.group(1).lower() not in EXTERNAL_SCHEMES:
                self.report(rel, line, f"link '{target}': only http, https and mailto addresses "
                            "may leave the repository")
            return
        self.links += 1
        if not target:
            self.report(rel, line, "empty link target")
            return
        path_part, _, anchor = target.partition("#")
        path_part = urllib.parse.unquote(path_part)
        anchor = urllib.parse.unquote(anchor)
        if path_part.startswith("/") or path_part.startswith("\\"):
            self.report(rel, line, f"link '{target}' is an absolute path: it points outside the "
                        "repository")
            return
        if path_part:
            resolved = os.path.normpath(os.path.join(os.path.dirname(source), path_part))
            # Compared without resolving symbolic links first, so that '../x' from the root is
            # outside even where the parent happens to be reachable another way.
            if not self.inside_root(resolved) or not self.inside_root(os.path.realpath(resolved)):
                self.report(rel, line, f"link '{target}' leaves the repository")
                return
            if not os.path.exists(resolved):
                self.report(rel, line, f"link '{target}': no such file "
                            f"{os.path.relpath(resolved, self.root)}")
                return
        else:
            resolved = source
        if not anchor:
            return
        if not resolved.endswith(".md") or os.path.isdir(resolved):
            return
        if anchor not in self.anchors(resolved):
            self.report(rel, line, f"link '{target}': no heading or <a id> with anchor "
                        f"'#{anchor}' in {os.path.relpath(resolved, self.root)}")

    def check_file(self, source):
        rel = os.path.relpath(source, self.root)
        with open(source, encoding="utf-8") as f:
            text = mask_code(f.read())

        def line_of(offset):
            return text.count("\n", 0, offset) + 1

        for m in INLINE_LINK_RE.finditer(text):
            self.check_target(source, rel, line_of(m.start()), m.group(2))
        for m in REFERENCE_DEF_RE.finditer(text):
            self.check_target(source, rel, line_of(m.start()), m.group(2))


def documents(root):
    names = [os.path.join(root, "README.md"), os.path.join(root, "CONTRIBUTING.md")]
    docs = os.path.join(root, "docs")
    if os.path.isdir(docs):
        names += sorted(os.path.join(docs, n) for n in os.listdir(docs) if n.endswith(".md"))
    return names


def check(root):
    """The problems of the documents under root, and the number of relative links checked."""
    checker = Checker(root)
    for path in documents(checker.root):
        if not os.path.isfile(path):
            checker.problems.append(f"{os.path.relpath(path, checker.root)}:0: missing")
            continue
        checker.check_file(path)
    return checker.problems, checker.links


# The self-test's tree: every kind of link once, each good one beside a broken one.
SELF_TEST_FILES = {
    "README.md": """# Top

## Same
## Same
## 6.4b `models` and `--model`
Setext heading
--------------
<a id="custom"></a>

[a](#same) [b](#same-1) [c](docs/a.md#64b-models-and---model) [d](#setext-heading)
[e](#custom) [f](docs/a.md) [g](docs/) [h](<docs/a.md>) [i](docs/a.md "title") [j
wrapped](docs/a.md#nope)
[k](docs/gone.md) [l](/etc/passwd) [m](../shared/x.md) [n](#same-2) [o](file:///etc/passwd)
[p](https://example.org/x) [q](mailto:a@example.org)

[ref]: docs/gone2.md

    [indented code](gone3.md)

```
[fenced](gone4.md)
```
and `[a code span](gone5.md)`

- item

      [code in a list](gone6.md)

  [paragraph in a list](#top)
""",
    "CONTRIBUTING.md": "[readme](README.md#top)\n",
    "docs/a.md": """# A

## 6.4b `models` and `--model`

[up](../README.md#same-1) [out](../../x.md) [self](#a)
""",
}
SELF_TEST_EXPECTED = [
    "README.md:11: link 'docs/a.md#nope': no heading or <a id> with anchor '#nope' in docs/a.md",
    "README.md:13: link 'docs/gone.md': no such file docs/gone.md",
    "README.md:13: link '/etc/passwd' is an absolute path: it points outside the repository",
    "README.md:13: link '../shared/x.md' leaves the repository",
    "README.md:13: link '#same-2': no heading or <a id> with anchor '#same-2' in README.md",
    "README.md:13: link 'file:///etc/passwd': only http, https and mailto addresses may leave "
    "the repository",
    "README.md:16: link 'docs/gone2.md': no such file docs/gone2.md",
    "docs/a.md:5: link '../../x.md' leaves the repository",
]


def self_test():
    """Runs the checker on a tree with known links; 0 when it finds exactly the broken ones."""
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        root = os.path.join(tmp, "repo")
        for name, text in SELF_TEST_FILES.items():
            os.makedirs(os.path.dirname(os.path.join(root, name)), exist_ok=True)
            with open(os.path.join(root, name), "w", encoding="utf-8") as f:
                f.write(text)
        problems, _ = check(root)
    if problems == SELF_TEST_EXPECTED:
        print(f"docs links self-test: the {len(problems)} broken links found, no other")
        return 0
    print("docs links self-test: expected")
    print("\n".join(SELF_TEST_EXPECTED))
    print("got")
    print("\n".join(problems))
    return 1


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) != 2:
        print("usage: docs_links_check.py ROOT | --self-test", file=sys.stderr)
        return 2
    problems, links = check(argv[1])
    for problem in problems:
        print(problem)
    if problems:
        return 1
    print(f"docs links: {links} relative links checked, all resolve")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
