#!/usr/bin/env python3
"""Runs every command of README.md and docs/guide.md, in order, as a new user would.

The commands are read from the documents themselves, so they cannot drift from what afm
does: every indented code line whose first word is `afm` or `$afm` (with its `\\`
continuation lines), and the shell variables such lines use (`G=...`). Lines of output
shown in the docs (`afm import: error: ...`) and tools other than afm are left out. The
commands run in a fresh temporary folder holding links to the repository's data/ and
examples/, with `afm` the binary given; a command the README already ran is not run again.

    walkthrough.py AFM_BINARY SOURCE_DIR
"""

import os
import re
import shlex
import subprocess
import sys
import tempfile
import time

DOCS = ["README.md", "docs/guide.md"]
OUTPUT_LINE = re.compile(r"^\$?afm [a-z-]+: (error|warning|no):")
COMMAND = re.compile(r"^\$?afm(\s|$)")
ASSIGNMENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*=\S")


def commands(path):
    """The runnable lines of one markdown file, continuation lines joined."""
    out = []
    lines = open(path, encoding="utf-8").read().splitlines()
    in_fence = False
    i = 0
    while i < len(lines):
        line = lines[i]
        i += 1
        if line.startswith("```"):
            in_fence = not in_fence
            continue
        if in_fence or not line.startswith("    "):
            continue
        text = line.strip()
        while text.endswith("\\") and i < len(lines):
            text = text[:-1] + " " + lines[i].strip()
            i += 1
        text = re.sub(r"\s+#\s.*$", "", text).strip()  # a trailing comment
        if OUTPUT_LINE.match(text):
            continue
        if ASSIGNMENT.match(text) and not text.startswith("afm="):
            out.append(text)
        elif COMMAND.match(text):
            out.append(text)
    return out


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    afm = os.path.abspath(sys.argv[1])
    source = os.path.abspath(sys.argv[2])
    all_commands = []
    for doc in DOCS:
        found = commands(os.path.join(source, doc))
        if not any(COMMAND.match(c) for c in found):
            print(f"walkthrough: {doc} has no afm command; has its layout changed?", file=sys.stderr)
            return 1
        all_commands += [(doc, c) for c in found]
    with tempfile.TemporaryDirectory(prefix="afm-walkthrough-") as work:
        for name in ("data", "examples"):
            os.symlink(os.path.join(source, name), os.path.join(work, name))
        env = dict(os.environ, AFM_NO_PROGRESS="1")
        # `afm` and `$afm` both name the binary under test; variables set by the docs persist.
        prelude = f"afm() {{ {shlex.quote(afm)} \"$@\"; }}; afm={shlex.quote(afm)}; set -e; "
        state = ""
        done = set()
        for n, (doc, cmd) in enumerate(all_commands, 1):
            if ASSIGNMENT.match(cmd):
                state += cmd + "; "
                print(f"[{n}] {doc}: {cmd}", flush=True)
                continue
            # The guide repeats some of the README's commands; afm is deterministic and
            # their inputs are the same, so a repeat would write the same files again.
            key = " ".join(cmd.lstrip("$").split())
            if "$" in key:  # it uses the docs' variables
                key = state + key
            if key in done:
                print(f"[{n}] {doc}: {cmd}  (ran above)", flush=True)
                continue
            done.add(key)
            start = time.monotonic()
            r = subprocess.run(["bash", "-c", prelude + state + cmd], cwd=work, env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            took = time.monotonic() - start
            print(f"[{n}] {doc}: {cmd}  ({took:.1f} s, exit {r.returncode})", flush=True)
            if r.returncode != 0:
                print(f"walkthrough: '{cmd}' of {doc} exited {r.returncode}:\n{r.stderr}", file=sys.stderr)
                return 1
            if "warning:" in r.stderr:
                print(f"walkthrough: '{cmd}' of {doc} warned:\n{r.stderr}", file=sys.stderr)
                return 1
    print(f"walkthrough: {len(all_commands)} lines of {', '.join(DOCS)} ran")
    return 0


if __name__ == "__main__":
    sys.exit(main())
