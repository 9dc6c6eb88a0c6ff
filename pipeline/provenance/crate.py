#!/usr/bin/python3
"""make crate: the provenance of a preset's event log as an RO-Crate 1.1 (ro-crate-metadata.json).

    crate.py --log build/events-PRESET.jsonl [--check]

The crate's root is the repository (the event log's paths are relative to it): the metadata file is
ro-crate-metadata.json at the repository root (not committed), and its data entities name the files
by their paths from there. It holds the software (flatchute, with its commit, build flags, compiler and libraries), every
input and output file of the latest successful event of each step with its SHA-256 and size, and one
CreateAction per such event with its command, start and end time, inputs (object) and outputs
(result). --check validates an existing crate against the specification's requirements (below) and
that every file it names is on disk with its SHA-256.
"""
import argparse
import datetime
import json
import os
import sys

from pipeline import ROOT
from pipeline.provenance.event_log import latest_successful, sha256

SPEC = "https://w3id.org/ro/crate/1.1"
# RO-Crate 1.1's context, and the one term we use that it lacks: each file's SHA-256, mapped as RO-Crate
# 1.2's context maps it (a JSON-LD processor drops a term no context defines).
CONTEXT = ["https://w3id.org/ro/crate/1.1/context", {"sha256": "http://schema.org/sha256"}]
# What a run directory holds that is no result: the run's lock (empty), temporary files.
NOT_RESULTS = (".lock", ".tmp")


def relative(path):
    """A path of the log as the crate names it: relative to the repository root, '/' separated."""
    return os.path.relpath(os.path.join(ROOT, path), ROOT).replace(os.sep, "/")


def build_crate(log):
    # A step that read this log (an earlier `make crate`) describes it: it is not one of its products.
    # Known by the log's file name, which `make audit` keeps when it replays the step on a copy.
    chosen = [e for e in latest_successful(log)
              if os.path.basename(log) not in {os.path.basename(p) for p in e["inputs"]}]
    if not chosen:
        sys.exit(f"error: {log} holds no successful event")
    builds = {e["build"].get("code_commit", "unknown"): e["build"] for e in chosen}
    files, actions, software = {}, [], []
    for commit, b in sorted(builds.items()):
        software.append({"@id": f"#flatchute-{commit[:12]}", "@type": "SoftwareApplication", "name": "flatchute",
                         "version": commit + (" (dirty)" if b.get("code_dirty") == "true" else ""),
                         "description": "DEM engine, analysis and fits of Brodu, Richard & Delannay's flat channel",
                         "softwareRequirements": ", ".join(f"{k} {v}" for k, v in sorted(b.items())
                                                            if k not in ("code_commit", "code_dirty"))})
    for e in chosen:
        def entities(paths):
            out = []
            for path, digest in sorted(paths.items()):
                if path.endswith(NOT_RESULTS):
                    continue
                name = relative(path)
                if name not in files:
                    size = os.path.getsize(os.path.join(ROOT, path)) if os.path.exists(os.path.join(ROOT, path)) else None
                    files[name] = {"@id": name, "@type": "File", "sha256": digest, "name": os.path.basename(name)}
                    if size is not None:
                        files[name]["contentSize"] = str(size)
                out.append({"@id": name})
            return out
        action = {"@id": f"#event-{e['id']}", "@type": "CreateAction", "name": e["step"],
                  "description": " ".join(e["command"]),
                  "instrument": {"@id": f"#flatchute-{e['build'].get('code_commit', 'unknown')[:12]}"},
                  "startTime": e["start"], "endTime": e["end"],
                  "object": entities(e["inputs"]), "result": entities(e["outputs"]),
                  "actionStatus": {"@id": "http://schema.org/CompletedActionStatus"}}
        actions.append(action)
    dates = sorted(e["end"] for e in chosen)
    root = {"@id": "./", "@type": "Dataset", "name": f"flatchute run log {os.path.basename(log)}",
            "description": "Simulations, analyses, fits and figures reproducing Brodu, Richard & Delannay, "
                           "'Shallow granular flows down flat frictional channels', with their provenance",
            "datePublished": dates[-1][:10], "license": {"@id": "#license"},
            "hasPart": [{"@id": name} for name in sorted(files)], "mentions": [{"@id": a["@id"]} for a in actions]}
    descriptor = {"@id": "ro-crate-metadata.json", "@type": "CreativeWork", "conformsTo": {"@id": SPEC},
                  "about": {"@id": "./"}}
    license_entity = {"@id": "#license", "@type": "CreativeWork", "name": "the repository's license terms",
                      "description": "as stated in the repository holding this crate"}
    return {"@context": CONTEXT,
            "@graph": [descriptor, root, license_entity] + software + actions + [files[n] for n in sorted(files)]}


def iso(text):
    datetime.datetime.fromisoformat(text)
    return True


def root_problems(by_id):
    """The metadata descriptor's and the root data entity's requirements."""
    problems = []
    d = by_id.get("ro-crate-metadata.json")
    if not d or d.get("@type") != "CreativeWork" or d.get("about", {}).get("@id") != "./" or \
            not d.get("conformsTo", {}).get("@id", "").startswith(SPEC):
        problems.append("metadata descriptor: @type CreativeWork, about ./ and conformsTo 1.1 are required")
    r = by_id.get("./")
    if not r:
        return problems + ["no root data entity ./"]
    types = r["@type"] if isinstance(r["@type"], list) else [r["@type"]]
    if "Dataset" not in types:
        problems.append("root data entity: @type Dataset is required")
    for key in ("name", "description", "datePublished", "license"):
        if key not in r:
            problems.append(f"root data entity: {key} is required")
    try:
        iso(r.get("datePublished", ""))
    except ValueError:
        problems.append("root data entity: datePublished is not ISO 8601")
    return problems


def part_problems(by_id, crate_dir):
    """Each data entity of the root's hasPart: a File in @graph, on disk, with the crate's SHA-256."""
    problems = []
    for part in by_id.get("./", {}).get("hasPart", []):
        e = by_id.get(part["@id"])
        if e is None:
            problems.append(f"hasPart {part['@id']} has no entity in @graph")
            continue
        if e.get("@type") != "File":
            problems.append(f"{part['@id']}: @type File expected")
        on_disk = os.path.join(crate_dir, part["@id"])
        if not os.path.exists(on_disk):
            problems.append(f"{part['@id']}: not on disk")
        elif sha256(on_disk) != e.get("sha256"):
            problems.append(f"{part['@id']}: SHA-256 differs from the crate's")
    return problems


def action_problems(graph, by_id):
    """Each CreateAction (a pipeline step): its instrument, times and results, all in @graph."""
    problems = []
    for a in (e for e in graph if e.get("@type") == "CreateAction"):
        for key in ("instrument", "startTime", "endTime", "result"):
            if key not in a:
                problems.append(f"{a['@id']}: {key} is required here")
        for ref in a.get("object", []) + a.get("result", []) + [a.get("instrument", {})]:
            if ref.get("@id") not in by_id:
                problems.append(f"{a['@id']}: {ref.get('@id')} is not in @graph")
        for key in ("startTime", "endTime"):
            try:
                iso(a.get(key, ""))
            except ValueError:
                problems.append(f"{a['@id']}: {key} is not ISO 8601")
    return problems


def check(path):
    """The RO-Crate 1.1 requirements (metadata descriptor, root data entity, data entities, context) and
    the files themselves. Returns a list of problems."""
    problems = []
    crate = json.load(open(path))
    if crate.get("@context") != CONTEXT:
        problems.append("@context is not the RO-Crate 1.1 context with the sha256 term")
    graph = crate.get("@graph", [])
    ids = [e.get("@id") for e in graph]
    if len(ids) != len(set(ids)):
        problems.append("duplicate @id in @graph")
    by_id = {e["@id"]: e for e in graph}
    return problems + root_problems(by_id) + part_problems(by_id, os.path.dirname(os.path.abspath(path))) + \
        action_problems(graph, by_id)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--log", required=True)
    ap.add_argument("--out", default=os.path.join(ROOT, "ro-crate-metadata.json"))
    ap.add_argument("--check", action="store_true", help="validate the crate at --out instead of writing it")
    args = ap.parse_args()
    if args.check:
        problems = check(args.out)
        for p in problems:
            print(f"  {p}")
        print(f"{args.out}: {'valid' if not problems else f'{len(problems)} problems'} (RO-Crate 1.1 requirements)")
        sys.exit(1 if problems else 0)
    if not os.path.exists(args.log):
        sys.exit(f"error: no event log {args.log}: run `make figures` with the same PRESET first")
    crate = build_crate(args.log)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out + ".tmp", "w") as f:
        json.dump(crate, f, indent=1, ensure_ascii=False)
        f.write("\n")
    os.replace(args.out + ".tmp", args.out)
    n_files = sum(1 for e in crate["@graph"] if e.get("@type") == "File")
    n_actions = sum(1 for e in crate["@graph"] if e.get("@type") == "CreateAction")
    print(f"{args.out}: {n_actions} CreateActions, {n_files} files")


if __name__ == "__main__":
    main()
