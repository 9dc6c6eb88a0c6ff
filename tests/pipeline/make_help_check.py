#!/usr/bin/python3
"""`make help` lists every target the Makefiles declare .PHONY, each with its one line (a `## name: text`
comment above the rule), and no line for a target that does not exist. Run by CTest."""
import os
import re
import subprocess

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
phony, documented = set(), {}
for name in ("Makefile", os.path.join("pipeline", "pipeline.mk")):
    text = open(os.path.join(root, name)).read()
    for line in text.splitlines():
        if line.startswith(".PHONY:"):
            phony.update(line.split(":", 1)[1].split())
        m = re.match(r"^## ([a-z][a-z-]*): (.+)$", line)
        if m:
            documented[m.group(1)] = m.group(2)
assert phony == set(documented), f"without a line: {sorted(phony - set(documented))}; a line without a target: {sorted(set(documented) - phony)}"
out = subprocess.run(["make", "--no-print-directory", "-C", root, "help"], capture_output=True, text=True, check=True).stdout
# Only help's own lines ("  target  text"): make may first remake the preset's runs.mk, and echo it.
listed = {m.group(1): m.group(2) for m in (re.match(r"^  ([a-z][a-z-]*) +(.+)$", line) for line in out.splitlines()) if m}
assert listed == documented, (listed, documented)
print(f"make help: {len(listed)} targets, each with its line")
