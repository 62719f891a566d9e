#!/usr/bin/python3
"""Runs the example commands of README.md and docs/*.md, so that none of them goes stale.

    /usr/bin/python3 tests/docs/run_doc_commands.py [--build-dir DIR] [--list] [--file NAME]

What is run. Every fenced block marked ```sh, ```bash or ```python of README.md and docs/*.md:
- in a shell block, each command (a line; a line ending in a backslash or followed by indented
  lines continues onto them; blank and comment lines are not commands). A command starting with
  `build/apps/sloshdock`, `tools/` or `PYTHONPATH=` runs as written, one starting with
  `sloshdock ` as `build/apps/sloshdock ...`; any other command (`bash scripts/setup`, `mpirun`,
  `sudo`, a heredoc) must be marked skip, or the test fails;
- a python block as one script, with `PYTHONPATH=build/python /usr/bin/python3`.

Links. Every relative link of these pages must lead to an existing file and, with a #anchor,
to one of the linked page's headings; a broken link fails the test before anything runs.

What is skipped. Commands that take over a minute, need MPI or OpenFOAM, install packages or write
into models/ or results/ are marked in the Markdown by a comment on the line right before the
block, with the reason (several such lines may precede one block):

    <!-- docs-test: skip (trains for 20 minutes) -->           every command of the block
    <!-- docs-test: skip 2,3 (needs MPI) -->                    the block's commands 2 and 3
    <!-- docs-test: skip 1-3 (needs OpenFOAM) -->               commands 1 to 3

Where it runs. Each file's commands run in order (a command may use an earlier one's output),
from the top folder of a temporary copy of the repository's tracked files (as they are in the
working tree) with build/ a link to the build folder: `out/...`, `my_ppo.yaml` and the like land
in the temporary folder, and the repository itself is never written to, also while someone
edits it. The copy is made a git repository of its own; after the file's commands its
`git status --porcelain` must show no tracked file changed and nothing new under models/ or
results/. A command fails the test when it exits non-zero or runs longer than --timeout seconds.
Commands that took more than a minute are named at the end, to be marked skip.
The ctest test docs.commands (label docs, part of scripts/test) runs this script.
"""
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SHELL_LANGS = {"sh", "bash", "shell"}
PYTHON_LANGS = {"python", "py"}
RUN_PREFIXES = ("build/apps/sloshdock", "tools/", "PYTHONPATH=")
MARKER = re.compile(r"^<!--\s*docs-test:\s*skip(?:\s+([0-9][0-9,\s-]*?))?\s*\((.+)\)\s*-->\s*$")
SLOW_SECONDS = 60.0


class DocError(Exception):
    """A malformed marker or block, named by file and line."""


class Command:
    def __init__(self, path, line, lang, number, text):
        self.path = path        # file, relative to the repository root
        self.line = line        # first line of the command in the file (1-based)
        self.lang = lang        # "sh" or "python"
        self.number = number    # the command's number within its block (1-based)
        self.text = text        # the command (shell) or the whole script (python)
        self.skip = None        # the marker's reason, or None to run it

    def where(self):
        return f"{self.path}:{self.line}"

    def shown(self):
        first = self.text.strip().splitlines()[0] if self.text.strip() else ""
        return first if self.lang == "sh" else f"python block: {first} ..."


def parse_spec(spec, where):
    """The command numbers of a marker's spec ("2,3", "1-3"); None for the whole block."""
    if spec is None:
        return None
    numbers = set()
    for part in spec.replace(" ", "").split(","):
        if re.fullmatch(r"\d+", part):
            numbers.add(int(part))
        elif re.fullmatch(r"\d+-\d+", part):
            a, b = map(int, part.split("-"))
            if a > b:
                raise DocError(f"{where}: range {part} runs backwards")
            numbers.update(range(a, b + 1))
        else:
            raise DocError(f"{where}: cannot read the command numbers '{spec}'")
    return numbers


def shell_commands(lines, first_line):
    """The logical commands of a shell block: (line number, text) pairs."""
    commands = []
    continued = False
    for offset, raw in enumerate(lines):
        line = raw.rstrip()
        stripped = line.strip()
        if continued or (commands and raw[:1].isspace() and stripped):
            # A backslash continuation, or an indented line (a synopsis wrapped for reading).
            commands[-1][1] += ("\n" if continued else " ") + line
        elif stripped and not stripped.startswith("#"):
            commands.append([first_line + offset, line])
        else:
            continued = False
            continue
        continued = line.endswith("\\")
    return [(n, text) for n, text in commands]


def parse_file(path):
    """The commands of one Markdown file, with their skip reasons."""
    rel = os.path.relpath(path, ROOT)
    lines = open(path, encoding="utf-8").read().splitlines()
    commands = []
    markers = []  # (numbers or None, reason, line) waiting for the next block
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.lstrip().startswith("<!--") and "docs-test" in line:
            m = MARKER.match(line.strip())
            if not m:
                raise DocError(f"{rel}:{i + 1}: cannot read the marker '{line.strip()}' (expected "
                               "<!-- docs-test: skip [N,M-K] (reason) -->)")
            markers.append((parse_spec(m.group(1), f"{rel}:{i + 1}"), m.group(2).strip(), i + 1))
            i += 1
            continue
        fence = re.match(r"^```\s*([A-Za-z0-9_+-]*)", line)
        if not fence:
            if markers and line.strip():
                raise DocError(f"{rel}:{markers[-1][2]}: a docs-test marker must be right before a "
                               "fenced block")
            i += 1
            continue
        # A fenced block: collect it up to the closing fence.
        lang = fence.group(1).lower()
        start = i + 1
        j = start
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        if j == len(lines):
            raise DocError(f"{rel}:{i + 1}: the block is never closed")
        body = lines[start:j]
        if lang in SHELL_LANGS:
            block = [Command(rel, n, "sh", k + 1, text)
                     for k, (n, text) in enumerate(shell_commands(body, start + 1))]
        elif lang in PYTHON_LANGS:
            block = [Command(rel, start + 1, "python", 1, "\n".join(body) + "\n")]
        else:
            block = []
        if markers and not block:
            raise DocError(f"{rel}:{markers[-1][2]}: the marker is before a block with no commands")
        for numbers, reason, where in markers:
            if numbers is not None and (max(numbers) > len(block)):
                raise DocError(f"{rel}:{where}: the block below has {len(block)} commands, the "
                               f"marker names command {max(numbers)}")
            for command in block:
                if numbers is None or command.number in numbers:
                    command.skip = reason
        commands += block
        markers = []
        i = j + 1
    if markers:
        raise DocError(f"{rel}:{markers[-1][2]}: a docs-test marker must be right before a block")
    return commands


def heading_anchors(path):
    """The anchors GitHub gives the headings of a Markdown file."""
    anchors, in_block = set(), False
    for line in open(path, encoding="utf-8").read().splitlines():
        if line.startswith("```"):
            in_block = not in_block
        elif not in_block and re.match(r"^#{1,6} ", line):
            text = line.lstrip("#").strip().lower()
            anchors.add(re.sub(r"[^\w\- ]", "", text).replace(" ", "-"))
    return anchors


def broken_links(path):
    """The relative links of a Markdown file whose file or #anchor does not exist."""
    broken, in_block = [], False
    for number, line in enumerate(open(path, encoding="utf-8").read().splitlines(), 1):
        if line.startswith("```"):
            in_block = not in_block
            continue
        if in_block:
            continue
        for target in re.findall(r"\]\(([^)\s]+)\)", re.sub(r"`[^`]*`", "", line)):
            if re.match(r"^[a-z]+:", target):
                continue  # http:, https:, mailto:
            file_part, _, anchor = target.partition("#")
            linked = (os.path.normpath(os.path.join(os.path.dirname(path), file_part))
                      if file_part else path)
            if not os.path.exists(linked):
                broken.append(f"{os.path.relpath(path, ROOT)}:{number}: {target}: no such file")
            elif anchor and linked.endswith(".md") and anchor not in heading_anchors(linked):
                broken.append(f"{os.path.relpath(path, ROOT)}:{number}: {target}: no such heading")
    return broken


def runnable(command, have_python):
    """(the shell text to run, or None), and why not if None."""
    text = command.text.strip()
    if command.lang == "python":
        return (None, "the Python module is not built") if not have_python else (text, None)
    if text.startswith("sloshdock "):
        text = "build/apps/" + text
    if not text.startswith(RUN_PREFIXES):
        return None, ("not a command this test runs (it runs build/apps/sloshdock, sloshdock, "
                      "tools/ and PYTHONPATH=...): mark the block "
                      "<!-- docs-test: skip (reason) -->")
    if text.startswith("PYTHONPATH=") and not have_python:
        return None, "the Python module is not built"
    return text, None


def tracked_files():
    """The repository's tracked files that exist in the working tree, or None without git."""
    try:
        out = subprocess.run(["git", "-C", ROOT, "ls-files", "-z"], check=True,
                             capture_output=True).stdout.decode()
    except (OSError, subprocess.CalledProcessError):
        return None
    return [f for f in out.split("\0") if f and os.path.lexists(os.path.join(ROOT, f))]


def git(repo, *args):
    """Output of a git command in repo (identity and hooks of the user left out), or None."""
    try:
        return subprocess.run(["git", "-C", repo, "-c", "user.name=docs-test",
                               "-c", "user.email=docs-test@localhost",
                               "-c", "core.hooksPath=/dev/null", "-c", "commit.gpgsign=false",
                               *args],
                              check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None


def changed_files(repo):
    """What the commands changed among the copy's tracked files, and what they added under
    models/ or results/ (`git status --porcelain` lines); None when git is not there."""
    status = git(repo, "status", "--porcelain", "--untracked-files=all")
    if status is None:
        return None
    return [line for line in status.splitlines()
            if not line.startswith("??") or line[3:].startswith(("models/", "results/"))]


def make_copy(dest, files, build_dir):
    """A copy of the repository's files in dest, with build/ a link to the build folder."""
    if files is None:
        shutil.copytree(ROOT, dest, symlinks=True, ignore=shutil.ignore_patterns(
            ".git", "build", "build-*", "out"))
    else:
        for f in files:
            if f == "build" or f.startswith(("build/", "out/")):
                continue
            target = os.path.join(dest, f)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            shutil.copy2(os.path.join(ROOT, f), target, follow_symlinks=False)
    if os.path.lexists(os.path.join(dest, "build")):
        shutil.rmtree(os.path.join(dest, "build"))
    os.symlink(build_dir, os.path.join(dest, "build"))
    # A repository of its own, so that `git status` shows what the commands changed.
    if not (git(dest, "init", "-q") is not None and git(dest, "add", "-A") is not None
            and git(dest, "commit", "-q", "-m", "the files before the commands") is not None):
        shutil.rmtree(os.path.join(dest, ".git"), ignore_errors=True)


def run_one(command, text, cwd, build_dir, timeout):
    """(seconds, None) on success, (seconds, message) on failure."""
    env = dict(os.environ, MPLBACKEND="Agg")
    if command.lang == "python":
        script = os.path.join(cwd, f".docs_snippet_{command.line}.py")
        open(script, "w", encoding="utf-8").write(text + "\n")
        argv = ["/usr/bin/python3", script]
        env["PYTHONPATH"] = os.path.join(cwd, "build", "python")
    else:
        argv = ["bash", "-e", "-o", "pipefail", "-c", text]
    start = time.monotonic()
    try:
        result = subprocess.run(argv, cwd=cwd, env=env, stdin=subprocess.DEVNULL,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout)
    except subprocess.TimeoutExpired as e:
        tail = (e.output or b"").decode(errors="replace").splitlines()[-20:]
        return time.monotonic() - start, (f"still running after {timeout:.0f} s (mark it skip with "
                                          "its time)\n" + "\n".join(tail))
    seconds = time.monotonic() - start
    if result.returncode != 0:
        tail = result.stdout.decode(errors="replace").splitlines()[-30:]
        return seconds, f"exit status {result.returncode}\n" + "\n".join(tail)
    return seconds, None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build-dir", default=os.path.join(ROOT, "build"),
                        help="the build folder that build/ stands for (default: build)")
    parser.add_argument("--list", action="store_true", help="list the commands, run nothing")
    parser.add_argument("--file", action="append", default=[],
                        help="only this Markdown file (relative to the repository; repeatable)")
    parser.add_argument("--timeout", type=float, default=300.0,
                        help="seconds a command may take before it fails (default 300)")
    parser.add_argument("--keep", action="store_true", help="keep the temporary folders")
    args = parser.parse_args()

    build_dir = os.path.abspath(args.build_dir)
    if not os.access(os.path.join(build_dir, "apps", "sloshdock"), os.X_OK):
        print(f"run_doc_commands: {build_dir}/apps/sloshdock not found; build first",
              file=sys.stderr)
        return 2
    have_python = os.path.exists(os.path.join(build_dir, "python", "sloshdock", "__init__.py"))

    paths = [os.path.join(ROOT, "README.md")]
    paths += sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))
    if args.file:
        paths = [p for p in paths if os.path.relpath(p, ROOT) in args.file]
        if not paths:
            print(f"run_doc_commands: no such file among README.md and docs/*.md: {args.file}",
                  file=sys.stderr)
            return 2
    try:
        per_file = [(p, parse_file(p)) for p in paths]
    except DocError as e:
        print(f"run_doc_commands: {e}", file=sys.stderr)
        return 1

    # Every relative link and #anchor of the pages must lead somewhere.
    broken = [b for p in paths for b in broken_links(p)]
    for b in broken:
        print(f"run_doc_commands: broken link {b}", file=sys.stderr)
    if broken:
        return 1

    if args.list:
        for _, commands in per_file:
            for c in commands:
                state = f"skip ({c.skip})" if c.skip else "run"
                print(f"{c.where():24} {state}: {c.shown()}")
        return 0

    files = tracked_files()
    failures, slow, ran, skipped = [], [], 0, []
    total_start = time.monotonic()
    for path, commands in per_file:
        if not commands:
            continue
        work = tempfile.mkdtemp(prefix="sloshdock-docs-")
        try:
            repo = os.path.join(work, "repo")
            make_copy(repo, files, build_dir)
            for c in commands:
                if c.skip:
                    skipped.append(c)
                    print(f"skip {c.where():24} ({c.skip}): {c.shown()}", flush=True)
                    continue
                text, why_not = runnable(c, have_python)
                if text is None:
                    if why_not.startswith("not a command"):
                        failures.append((c, why_not))
                        print(f"FAIL {c.where():24} {c.shown()}\n     {why_not}", flush=True)
                    else:
                        c.skip = why_not
                        skipped.append(c)
                        print(f"skip {c.where():24} ({why_not}): {c.shown()}", flush=True)
                    continue
                seconds, error = run_one(c, text, repo, build_dir, args.timeout)
                ran += 1
                if seconds > SLOW_SECONDS:
                    slow.append((c, seconds))
                if error:
                    failures.append((c, error))
                    print(f"FAIL {c.where():24} {seconds:6.1f} s  {c.shown()}", flush=True)
                    print("     " + error.replace("\n", "\n     "), flush=True)
                else:
                    print(f"ok   {c.where():24} {seconds:6.1f} s  {c.shown()}", flush=True)
            changed = changed_files(repo) if os.path.isdir(os.path.join(repo, ".git")) else None
            if changed:
                failures.append((None, f"{path}: the commands changed tracked files"))
                print(f"FAIL {os.path.relpath(path, ROOT)}: its commands changed tracked files or "
                      "wrote into models/ or results/ (git status --porcelain of the copy):\n     "
                      + "\n     ".join(changed), flush=True)
            elif changed is None:
                print(f"     {os.path.relpath(path, ROOT)}: no git, tracked files not checked",
                      flush=True)
        finally:
            if args.keep:
                print(f"     (kept {work})")
            else:
                shutil.rmtree(work, ignore_errors=True)

    print(f"\n{ran} commands run, {len(skipped)} skipped, {len(failures)} failed, "
          f"{time.monotonic() - total_start:.0f} s in all")
    for c, seconds in slow:
        print(f"slow: {c.where()} took {seconds:.0f} s (over a minute: mark it "
              f"<!-- docs-test: skip (about {seconds:.0f} s) -->): {c.shown()}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
