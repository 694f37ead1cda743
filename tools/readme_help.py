#!/usr/bin/python3
"""Rewrites the `--help` blocks of README.md from the built binary, so they stay current.

The README's "Command reference" holds one ```text block after the heading "## Command
reference" (the top-level help) and one after each "### riemesh NAME" heading; each is
replaced by what `riemesh [NAME] --help` prints now.

    /usr/bin/python3 tools/readme_help.py --build build [--check]

--check changes nothing and exits with status 1 when a block is out of date.
"""

import argparse
import os
import re
import subprocess
import sys


def help_text(riemesh, command):
    args = [riemesh] + ([command] if command else []) + ["--help"]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    return out.rstrip("\n") + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build", help="build directory holding tools/cli/riemesh")
    ap.add_argument("--riemesh", help="the riemesh binary (default BUILD/tools/cli/riemesh)")
    ap.add_argument("--check", action="store_true", help="only report whether the blocks are current")
    args = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    readme = os.path.join(root, "README.md")
    riemesh = args.riemesh or os.path.join(os.path.abspath(args.build), "tools", "cli", "riemesh")
    with open(readme) as f:
        text = f.read()
    heading = re.compile(r"^(## Command reference[^\n]*|### riemesh (\w+))\n\n```text\n(.*?)```", re.M | re.S)

    def replace(m):
        return m.group(1) + "\n\n```text\n" + help_text(riemesh, m.group(2)) + "```"

    new, count = heading.subn(replace, text)
    if count == 0:
        sys.exit("readme_help: no help blocks found in README.md")
    if args.check:
        if new != text:
            print("README.md: --help blocks are out of date; run /usr/bin/python3 tools/readme_help.py --build build")
            sys.exit(1)
        print(f"README.md: {count} --help blocks are current")
        return
    with open(readme, "w") as f:
        f.write(new)
    print(f"README.md: {count} --help blocks rewritten")


if __name__ == "__main__":
    main()
