#!/usr/bin/env python3
"""Every reference to a document of this repository must resolve.

  tests/references/check_references.py [REPOSITORY_ROOT]

Scans the source, scripts, build files, configs and Markdown of the
repository (not build/, .deps/, results/, node_modules/ or .git/) for these references and
fails, naming FILE:LINE and the reference, for each one whose file does not
exist or whose section is not found:

- `docs/<name>.md` (also `../docs/<name>.md`): the file must exist. It may
  be followed by a section: `docs/<name>.md, Section` or
  `docs/<name>.md "Section"`
  (the section text runs to the closing parenthesis, a `;`, a quote, the
  end of the code span the citation sits in, or the end of the line, and
  may continue on the next line inside an open parenthesis; it starts with a capital letter, a digit, a backtick or
  a quote, so prose such as "docs/estimators.md, the range-bias" is not a
  section), or `docs/<name>.md §N` (also `§N, §M`): a heading of that file
  numbered N ("## 5. Estimation facts", "### 1.4 Smoothing").
- `README` and `DESIGN` (the Markdown files at the root): `README, Section`,
  `README: Section`, `README "Section"`, `README.md#anchor`. A bare `DESIGN`
  or `DESIGN.md` fails while there is no DESIGN.md.
- Relative Markdown links and images in .md files, `[text](path#anchor)`
  and `[text](#anchor)`: the path must exist inside the repository, and the
  anchor must be the GitHub anchor of a heading of the target.

Sections are compared with the headings case-insensitively, ignoring
backticks, asterisks and repeated spaces. Exit status 0 when every
reference resolves, 1 otherwise; 2 when the checker's own self-test (a
small repository of broken references it must all report, run first) fails.
This file itself is not scanned. Python 3 standard library only.
"""

import os
import pathlib
import re
import sys
import tempfile

SKIP_DIRS = {".git", "build", ".deps", "results", "out", "__pycache__", "node_modules"}
SOURCE_SUFFIXES = {".cc", ".h", ".cpp", ".hpp", ".py", ".sh", ".txt", ".toml",
                   ".md", ".json", ".cmake", ".yml", ".yaml"}

# A section citation ends at one of these (outside nested parentheses).
SECTION_START = re.compile(r"[A-Z0-9`'\"§]")
DOCS_FOLDER = "docs"


def doc_ref_pattern(folder):
    """A citation of a Markdown file in `folder`: group 1 the path, group 2
    an optional #anchor."""
    return re.compile(r"(?<![\w/.-])((?:\.\./)*" + re.escape(folder) +
                      r"/[\w.-]+\.md)(#[\w-]+)?")
ROOT_REF = re.compile(r"(?<![\w/.-])(README|DESIGN)(\.md)?\b(#[\w-]+)?")
MD_LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
SECTION_NUMBER = re.compile(r"§(\d+(?:\.\d+)*)")
COMMENT_LEADER = re.compile(r"^\s*(?://+|#+|\*+|--|;+)?\s?")


def source_files(root):
    this = pathlib.Path(__file__).resolve()
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if d not in SKIP_DIRS)
        for name in sorted(filenames):
            path = pathlib.Path(dirpath) / name
            if path.resolve() == this:
                continue
            if path.suffix in SOURCE_SUFFIXES or name == "CMakeLists.txt":
                yield path
            elif not path.suffix:
                try:
                    with open(path, "rb") as f:
                        if f.read(2) == b"#!":
                            yield path
                except OSError:
                    pass


def normalise(text):
    text = text.replace("`", "").replace("*", "")
    return " ".join(text.split()).strip().lower()


def github_anchor(heading):
    text = heading.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


class Headings:
    """The headings of the Markdown files, read once each."""

    def __init__(self):
        self.cache = {}

    def of(self, path):
        path = path.resolve()
        if path not in self.cache:
            titles, anchors, counts = [], set(), {}
            fence = None
            for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
                stripped = line.lstrip()
                if stripped.startswith("```") or stripped.startswith("~~~"):
                    marker = stripped[:3]
                    fence = None if fence == marker else (fence or marker)
                    continue
                if fence:
                    continue
                m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
                if not m:
                    continue
                title = m.group(1)
                titles.append(title)
                anchor = github_anchor(title.replace("`", ""))
                n = counts.get(anchor, 0)
                counts[anchor] = n + 1
                anchors.add(anchor if n == 0 else f"{anchor}-{n}")
            self.cache[path] = (titles, anchors)
        return self.cache[path]

    def has_section(self, path, section):
        titles, _ = self.of(path)
        want = normalise(section)
        return any(normalise(t) == want for t in titles)

    def has_number(self, path, number):
        titles, _ = self.of(path)
        pattern = re.compile(re.escape(number) + r"(\.?\s|\.?$)")
        return any(pattern.match(t.strip()) for t in titles)

    def has_anchor(self, path, anchor):
        _, anchors = self.of(path)
        return anchor.lower() in anchors


def section_after(lines, index, start):
    """The section cited right after position `start` of lines[index], or
    None. Follows a citation that is wrapped inside an open parenthesis."""
    line = lines[index]
    rest = line[start:]
    quoted = None
    m = re.match(r"\s*(,|:)\s+", rest)
    if m:
        rest = rest[m.end():]
    else:
        m = re.match(r"\s+\"", rest)
        if not m:
            return None
        rest = rest[m.end():]
        quoted = '"'
    if not quoted and not SECTION_START.match(rest):
        return None
    if not quoted and rest.startswith('"'):
        quoted = '"'
        rest = rest[1:]
    if not quoted and line[:start].count("`") % 2 == 1:
        quoted = "`"  # the citation is inside a code span: it ends with it
    open_before = line[:start].count("(") - line[:start].count(")") > 0
    text, depth, following = "", 0, index
    while True:
        for ch in rest:
            if quoted and ch == quoted:
                return text.strip()
            if not quoted:
                if ch == "(":
                    depth += 1
                elif ch == ")":
                    if depth == 0:
                        return text.strip().rstrip(".,:")
                    depth -= 1
                elif ch in ';"':
                    return text.strip().rstrip(".,:")
            text += ch
        # End of the line: a citation inside an open parenthesis (or quote)
        # may go on in the next comment line.
        following += 1
        if not (open_before or quoted) or following >= len(lines) or following > index + 3:
            return text.strip().rstrip(".,:")
        rest = COMMENT_LEADER.sub("", lines[following], count=1)
        text += " "


def check_file(path, root, headings, problems, doc_ref):
    rel = path.relative_to(root)
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as e:
        problems.append(f"{rel}: cannot read ({e})")
        return
    is_markdown = path.suffix == ".md"
    fence = None
    for i, line in enumerate(lines):
        where = f"{rel}:{i + 1}"
        stripped = line.lstrip()
        if is_markdown and (stripped.startswith("```") or stripped.startswith("~~~")):
            marker = stripped[:3]
            fence = None if fence == marker else (fence or marker)

        for m in doc_ref.finditer(line):
            if is_markdown and line[:m.start()].endswith("]("):
                continue  # a link target: checked as a link below
            target = (root / re.sub(r"^(\.\./)+", "", m.group(1))).resolve()
            ref = m.group(0)
            if not target.is_file():
                problems.append(f"{where}: {ref}: no such file")
                continue
            if m.group(2):
                if not headings.has_anchor(target, m.group(2)[1:]):
                    problems.append(f"{where}: {ref}: no heading with that anchor")
                continue
            after = line[m.end():]
            numbers = re.match(r"\s*,?\s*(§\d+(?:\.\d+)*(?:\s*(?:,|and)\s*§\d+(?:\.\d+)*)*)", after)
            if numbers:
                for n in SECTION_NUMBER.findall(numbers.group(1)):
                    if not headings.has_number(target, n):
                        problems.append(f"{where}: {ref} §{n}: no heading numbered {n}")
                continue
            section = section_after(lines, i, m.end())
            if section and not headings.has_section(target, section):
                problems.append(f"{where}: {ref}, {section}: no such heading in {m.group(1)}")

        for m in ROOT_REF.finditer(line):
            name, suffix, anchor = m.group(1), m.group(2), m.group(3)
            if suffix is None and line[m.end():m.end() + 1] in ("_", "-"):
                continue  # README_x, DESIGN-x: not the file
            target = root / f"{name}.md"
            ref = m.group(0)
            if not target.is_file():
                problems.append(f"{where}: {ref}: no {name}.md at the root")
                continue
            if anchor:
                if not headings.has_anchor(target, anchor[1:]):
                    problems.append(f"{where}: {ref}: no heading with that anchor in {name}.md")
                continue
            section = section_after(lines, i, m.end())
            if section and not headings.has_section(target, section):
                problems.append(f"{where}: {ref}, {section}: no such heading in {name}.md")

        if not is_markdown or fence:
            continue
        for m in MD_LINK.finditer(line):
            link = m.group(1).strip("<>")
            if re.match(r"^[a-z][a-z0-9+.-]*:", link):
                continue  # http:, https:, mailto:
            path_part, _, anchor = link.partition("#")
            if path_part.startswith("/"):
                problems.append(f"{where}: ({link}): an absolute path")
                continue
            target = (path.parent / path_part).resolve() if path_part else path.resolve()
            try:
                target.relative_to(root)
            except ValueError:
                problems.append(f"{where}: ({link}): outside the repository")
                continue
            if not target.exists():
                problems.append(f"{where}: ({link}): no such file")
                continue
            if anchor:
                if target.suffix != ".md" or not headings.has_anchor(target, anchor):
                    problems.append(f"{where}: ({link}): no heading with anchor #{anchor}")


def scan(root, docs_folder=DOCS_FOLDER):
    headings = Headings()
    doc_ref = doc_ref_pattern(docs_folder)
    problems, scanned = [], 0
    for path in source_files(root):
        scanned += 1
        check_file(path, root, headings, problems, doc_ref)
    return problems, scanned


# The self-test: each line of SELF_TEST_CODE cites something that does not
# resolve (and must be reported); SELF_TEST_GOOD cites what does. Its
# documents folder is "manual", not "docs", so that none of these made-up
# citations reads as one of this repository's.
SELF_TEST_DOC = """# Guide

## 2. Numbered

### 2.1 Sub

## The `--out` policy
"""
SELF_TEST_GOOD = """// manual/guide.md, The --out policy; manual/guide.md §2, §2.1
// (manual/guide.md, The `--out`
// policy) and README, Intro; manual/guide.md#the---out-policy
"""
SELF_TEST_CODE = """// manual/missing.md
// manual/guide.md, No such section
// (manual/guide.md, Numbered
// elsewhere)
// manual/guide.md §3
// manual/guide.md §2.1, §2.2
// README, Performance
// README "Output directories"
// README.md#no-anchor
// DESIGN Outputs
"""
SELF_TEST_README = """# Project

## Intro

[guide](manual/guide.md#2-numbered) [bad](manual/guide.md#none) [gone](manual/gone.md)
[up](../outside.md) ![img](manual/none.png)
"""


def self_test():
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / "manual").mkdir()
        (root / "manual" / "guide.md").write_text(SELF_TEST_DOC)
        (root / "README.md").write_text(SELF_TEST_README)
        (root / "good.cc").write_text(SELF_TEST_GOOD)
        (root / "bad.cc").write_text(SELF_TEST_CODE)
        problems, _ = scan(root, docs_folder="manual")
        expected = {f"bad.cc:{n}" for n in (1, 2, 3, 5, 6, 7, 8, 9, 10)}
        expected |= {"README.md:5", "README.md:6"}
        found = {p.split(": ", 1)[0] for p in problems}
        ok = found == expected and len(problems) == len(expected) + 2
        if not ok:
            print("check_references: self-test failed; reported:", file=sys.stderr)
            for p in problems:
                print("  " + p, file=sys.stderr)
            print(f"  expected exactly: {sorted(expected)}", file=sys.stderr)
        return ok


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1
                        else pathlib.Path(__file__).resolve().parents[2]).resolve()
    if not (root / "README.md").is_file():
        print(f"check_references: {root}: no README.md (not the repository root?)",
              file=sys.stderr)
        return 2
    if not self_test():
        return 2
    problems, scanned = scan(root)
    for p in problems:
        print(p)
    print(f"check_references: {scanned} files, {len(problems)} unresolved reference(s)",
          file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
