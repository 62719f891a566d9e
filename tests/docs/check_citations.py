#!/usr/bin/python3
"""Checks that the repository cites only what it contains.

    /usr/bin/python3 tests/docs/check_citations.py

Fails, naming file and line, when a tracked file
- cites a developers' document that is not in the repository: the upper-case model and design
  references the project started from, or a folder named "shared" beside the checkout (their
  own pages are docs/physics.md and docs/design.md);
- names a Markdown file that no tracked file's path ends with (apart from the files the
  commands write, OUTPUT_PAGES);
- cites a section of docs/physics.md ("docs/physics.md 5a", "physics.md section 4",
  "docs/physics.md sections 3-5") that is not one of its numbered headings, or a rule of
  docs/design.md ("docs/design.md rule 4", "rules 4 and 8") that is not in its numbered list;
- (Markdown pages: README.md, docs/, results/, models/, configs/) has a relative link to a file
  that does not exist, or a #anchor that is not a heading of the linked page.
The ctest test docs.citations (label docs, part of scripts/test) runs this script.
"""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_doc_commands import ROOT, broken_links  # noqa: E402

# Built from pieces, so that this file does not match itself.
FORBIDDEN = [
    ("PHYSICS" + ".md", re.compile("PHYSICS" + r"\.md")),
    ("DESIGN" + ".md", re.compile("DESIGN" + r"\.md")),
    ("a path under " + "shared" + "/", re.compile(r"(?<![\w-])" + "shared" + r"/")),
]
# Markdown files that the commands write into their output folders.
OUTPUT_PAGES = {"table.md"}
MARKDOWN_NAME = re.compile(r"(?<![\w./-])((?:[\w.-]+/)*[\w-]+\.md)\b")
PHYSICS_CITATION = re.compile(
    r"physics\.md(?:\]\([^)]*\))?,?\s+(?:sections?\s+)?(\d+[ab]?(?:\s*(?:-|–|,|and)\s*\d+[ab]?)*)")
DESIGN_CITATION = re.compile(r"design\.md(?:\]\([^)]*\))?(?:'s)?\s+rules?\s+(\d+(?:\s*(?:-|,|and)\s*\d+)*)")
MARKDOWN_FOLDERS = ("docs/", "results/", "models/", "configs/")


def tracked_files():
    out = subprocess.run(["git", "-C", ROOT, "ls-files", "-z", "--cached", "--others", "--exclude-standard"], check=True,
                         capture_output=True).stdout.decode()
    return sorted(f for f in out.split("\0") if f and os.path.isfile(os.path.join(ROOT, f)))


def text_of(path):
    """The file's text (bytes that are not UTF-8 read as replacement characters)."""
    with open(os.path.join(ROOT, path), "rb") as f:
        data = f.read()
    return data.decode("utf-8", errors="replace")


def physics_sections():
    text = open(os.path.join(ROOT, "docs", "physics.md"), encoding="utf-8").read()
    return set(re.findall(r"^## (\d+[ab]?)\. ", text, re.MULTILINE))


def design_rules():
    text = open(os.path.join(ROOT, "docs", "design.md"), encoding="utf-8").read()
    rules = text.split("## Style rules", 1)
    if len(rules) < 2:
        return set()
    section = rules[1].split("\n## ", 1)[0]
    return set(re.findall(r"^(\d+)\. ", section, re.MULTILINE))


def numbers_in(citation):
    """'3-5' -> ['3', '5'] (the ends; a range's ends must both exist), '4 and 8' -> ['4', '8']."""
    return re.findall(r"\d+[ab]?", citation)


def main():
    files = tracked_files()
    sections, rules = physics_sections(), design_rules()
    problems = []
    if not sections:
        problems.append("docs/physics.md: no numbered '## N. ' headings found")
    if not rules:
        problems.append("docs/design.md: no numbered list under '## Style rules'")
    for path in files:
        text = text_of(path)
        for number, line in enumerate(text.splitlines(), 1):
            where = f"{path}:{number}"
            for name, pattern in FORBIDDEN:
                if pattern.search(line):
                    problems.append(f"{where}: cites {name}, which the repository does not hold")
            for name in MARKDOWN_NAME.findall(line):
                bare = name.lstrip("./")
                if bare in OUTPUT_PAGES:
                    continue
                if not any(f == bare or f.endswith("/" + bare) for f in files):
                    problems.append(f"{where}: names {name}, which is not in the repository")
            for citation in PHYSICS_CITATION.findall(line):
                for section in numbers_in(citation):
                    if section not in sections:
                        problems.append(f"{where}: cites docs/physics.md {section}, which has no "
                                        f"such section (it has {', '.join(sorted(sections))})")
            for citation in DESIGN_CITATION.findall(line):
                for rule in numbers_in(citation):
                    if rule not in rules:
                        problems.append(f"{where}: cites docs/design.md rule {rule}, which has "
                                        f"no such rule")
        if path.endswith(".md") and (path == "README.md" or path.startswith(MARKDOWN_FOLDERS)):
            problems += broken_links(os.path.join(ROOT, path))
    for problem in problems:
        print(problem)
    print(f"check_citations: {len(files)} tracked files, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
