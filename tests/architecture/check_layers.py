#!/usr/bin/python3
"""Every include points down the layers (docs/architecture.md):

    sim:      core <- schedule <- neighbor <- contact <- walls <- integrate <- average <- io <- app
    analysis: its own folders, and sim's core, average and io only
    pipeline: (package root) <- provenance <- report <- campaign; comparison <- bench, on the root

A file may include (a module import) its own layer and the layers below it, never one above; no
Python file edits sys.path (the pipeline is a package found from the repository's root). Run by
CTest; prints each include or import that runs against the layering and exits 1 if there is one."""
import ast
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIM = ["core", "schedule", "neighbor", "contact", "walls", "integrate", "average", "io", "app"]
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
# The pipeline's sub-packages, each with what it may import besides itself (docs/architecture.md).
PIPELINE_MAY_USE = {"": set(), "provenance": {""}, "report": {"", "provenance"},
                    "campaign": {"", "provenance", "report"}, "comparison": {""}, "bench": {"", "comparison"}}
SUBPACKAGES = {"provenance", "report", "campaign", "comparison", "bench"}


def package_of(dotted):
    """'' for pipeline itself and its top-level modules (results, make_runs), else the sub-package."""
    parts = dotted.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in SUBPACKAGES else ""


for base, dirs, files in os.walk(ROOT):
    dirs[:] = [d for d in dirs if not d.startswith((".", "build")) and d != "__pycache__"]
    for name in sorted(f for f in files if f.endswith(".py")):
        path = os.path.join(base, name)
        relative, text = os.path.relpath(path, ROOT), open(path).read()
        if "sys.path" in text and path != os.path.abspath(__file__):
            wrong.append(f"{relative} edits sys.path")
        if not relative.startswith("pipeline" + os.sep):
            continue
        mine = package_of(".".join(relative[:-3].split(os.sep)))
        for node in ast.walk(ast.parse(text)):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            for dotted in (n for n in names if n == "pipeline" or n.startswith("pipeline.")):
                theirs = package_of(dotted)
                if theirs != mine and theirs not in PIPELINE_MAY_USE[mine]:
                    wrong.append(f"{relative} (pipeline.{mine or '(root)'}) imports {dotted}")
for line in wrong:
    print(line)
print(f"{len(wrong)} includes or imports against the layering" if wrong else
      "every include and pipeline import points down the layers; no sys.path edit")
sys.exit(1 if wrong else 0)
