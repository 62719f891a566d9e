#!/usr/bin/python3
"""Where and how long a results page's run took: the line every results/ page carries.

    from run_provenance import made_at      # in a tools/ script
    made_at(seconds=231.0, threads=2)
    -> "at git revision 1a2b3c4 on vm (AMD EPYC, 2 cores, 23 GiB), wall time 3.9 min on 2 threads"

    tools/run_provenance.py [--seconds S] [--threads N]   # the same line, for shell scripts
"""
import argparse
import os
import platform
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def revision():
    """The checkout's short revision, with "+changes" when tracked files other than the results
    pages (which the run itself rewrites) differ from it."""
    try:
        short = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], check=True,
                               capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no",
                                "--", ".", ":!results", ":!README.md"],
                               check=True, capture_output=True, text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return short + ("+changes" if dirty else "")


def machine():
    """Host name, processor model, logical cores and memory, e.g. "vm (AMD EPYC, 2 cores, 23 GiB)"."""
    model = platform.processor() or platform.machine()
    memory = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    memory = f", {int(line.split()[1]) / 2**20:.0f} GiB"
                    break
    except OSError:
        pass
    return f"{platform.node()} ({model}, {os.cpu_count()} cores{memory})"


def made_at(seconds=None, threads=None):
    """The provenance clause of a results page: revision, machine and (when given) wall time."""
    text = f"at git revision {revision()} on {machine()}"
    if seconds is not None:
        text += f", wall time {seconds / 60:.1f} min"
        if threads is not None:
            text += f" on {threads} thread{'s' if threads != 1 else ''}"
    return text


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float)
    parser.add_argument("--threads", type=int)
    args = parser.parse_args()
    print(made_at(args.seconds, args.threads))
