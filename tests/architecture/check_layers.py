#!/usr/bin/python3
"""Every include points down the layers (docs/architecture.md):

    sim:      core <- neighbor <- contact <- walls <- integrate <- average <- io <- app
    analysis: its own folders, and sim's core, average and io only

A file may include its own layer and the layers below it, never one above. Run by CTest; prints
each include that runs against the layering and exits 1 if there is one."""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIM = ["core", "neighbor", "contact", "walls", "integrate", "average", "io", "app"]
ANALYSIS_MAY_USE = {"core", "average", "io"}
INCLUDE = re.compile(r'^\s*#include "(([a-z_]+)/[^"]+)"', re.M)


def sources(tree):
    for base, _, files in os.walk(os.path.join(ROOT, tree)):
        for name in sorted(files):
            if name.endswith((".hpp", ".cpp")):
                path = os.path.join(base, name)
                yield os.path.relpath(path, ROOT), open(path).read()


wrong = []
for path, text in sources("sim"):
    layer = path.split(os.sep)[1]
    for _, folder in INCLUDE.findall(text):
        if folder not in SIM or SIM.index(folder) > SIM.index(layer):
            wrong.append(f"{path} ({layer}) includes {folder}/")
for path, text in sources("analysis"):
    for include, folder in INCLUDE.findall(text):
        own = os.path.exists(os.path.join(ROOT, "analysis", include))  # analysis/app/ beside sim/app/
        if not own and folder not in ANALYSIS_MAY_USE:
            wrong.append(f"{path} (analysis) includes sim's {folder}/")
for line in wrong:
    print(line)
print(f"{len(wrong)} includes against the layering" if wrong else "every include points down the layers")
sys.exit(1 if wrong else 0)
