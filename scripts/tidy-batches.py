#!/usr/bin/env python3
"""Writes the batches scripts/lint.sh runs clang-tidy on, and names the sources of its findings.

Usage: scripts/tidy-batches.py BUILD_DIR OUT_DIR BATCH_SIZE SOURCE...
       scripts/tidy-batches.py --map OUT_DIR < FINDINGS

Each source is a file of lib/ or apps/ with its own command in BUILD_DIR/compile_commands.json.
Sources compiled with the same flags (one library's, or the afm command's) are joined, up to
BATCH_SIZE a batch, into one file of OUT_DIR: the sources' text one after the other, each
opened by a #line directive that names the source, so that every finding names the source's
own source and every NOLINT comment stands where it stood. clang-tidy names a finding by the
batch's own line; --map turns "BATCH:LINE:COL: ..." lines back into "SOURCE:LINE:COL: ...",
from OUT_DIR/sources.json (each batch's sources and the batch line each begins at). A batch's functions all lie
in its main file, so the static analyser follows paths through them as it does through a
source alone (a unity file that #includes the sources would leave them to the analyser's
header mode, which also analyses every system header). The heavy headers (CGAL, GDAL, Eigen,
nlohmann/json) are parsed once a batch instead of once a source: that is the whole gain.
OUT_DIR/compile_commands.json holds each batch's command: the first source's, with the batch
as its file and its sources' directories added with -iquote for their "local.hpp" includes.
Prints the batches' paths, one a line.
"""
import bisect
import re
import json
import os
import shlex
import sys


def remap(out):
    with open(os.path.join(out, "sources.json")) as f:
        starts = json.load(f)
    pattern = re.compile(r"^(.*?):(\d+):(\d+): (.*)$")
    for line in sys.stdin:
        m = pattern.match(line.rstrip("\n"))
        if m and m.group(1) in starts:
            spans = starts[m.group(1)]
            n = int(m.group(2))
            k = bisect.bisect_right([first for first, _ in spans], n) - 1
            first, path = spans[k]
            print("%s:%d:%s: %s" % (path, n - first, m.group(3), m.group(4)))
        else:
            print(line.rstrip("\n"))


def main():
    if sys.argv[1] == "--map":
        remap(sys.argv[2])
        return
    build, out, size, sources = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4:]
    with open(os.path.join(build, "compile_commands.json")) as f:
        commands = {os.path.realpath(c["file"]): c for c in json.load(f)}
    groups = {}
    for src in sources:
        path = os.path.realpath(src)
        c = commands[path]
        args = c["arguments"] if "arguments" in c else shlex.split(c["command"])
        # The flags without the source and its object: the same for every source of a target.
        key = []
        skip = False
        for a in args:
            if skip:
                skip = False
                continue
            if a == "-o":
                skip = True
                continue
            if a in ("-c", path, src) or os.path.realpath(a) == path:
                continue
            key.append(a)
        groups.setdefault(tuple(key), []).append((path, c["directory"]))
    os.makedirs(out, exist_ok=True)
    batches = []
    starts = {}
    for key, members in groups.items():
        for start in range(0, len(members), size):
            part = members[start:start + size]
            name = os.path.join(os.path.realpath(out), "batch_%02d.cpp" % len(batches))
            text = []
            spans = []
            line = 1
            for path, _ in part:
                with open(path) as f:
                    body = f.read()
                if not body.endswith("\n"):
                    body += "\n"
                text.append('#line 1 "%s"\n%s' % (path, body))
                spans.append((line, path))  # the batch's line of the #line directive: the source's line 0
                line += 1 + body.count("\n")
            starts[name] = spans
            new = "".join(text)
            old = None
            if os.path.exists(name):
                with open(name) as f:
                    old = f.read()
            if new != old:
                with open(name, "w") as f:
                    f.write(new)
            quoted = []
            for d in sorted({os.path.dirname(p) for p, _ in part}):
                quoted += ["-iquote", d]
            batches.append({"directory": part[0][1], "arguments": list(key) + quoted + ["-c", name], "file": name})
    with open(os.path.join(out, "compile_commands.json"), "w") as f:
        json.dump(batches, f, indent=1)
    with open(os.path.join(out, "sources.json"), "w") as f:
        json.dump(starts, f, indent=1)
    for b in batches:
        print(b["file"])


if __name__ == "__main__":
    main()
