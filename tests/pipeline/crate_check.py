#!/usr/bin/python3
"""`make crate`'s --check (pipeline/provenance/crate.py): a small valid RO-Crate passes, and each way of breaking
it (the context, the root's license, a file's bytes or its entity, a step's result or time, a
repeated @id) is named as its problem. Run by CTest."""
import copy
import hashlib
import json
import os
import sys
import tempfile

from pipeline.provenance.crate import CONTEXT, SPEC, check


def valid_crate(folder):
    """A crate of one file written by one step, that file on disk in `folder`."""
    with open(os.path.join(folder, "summary.csv"), "w") as f:
        f.write("quantity,value\n")
    digest = hashlib.sha256(open(os.path.join(folder, "summary.csv"), "rb").read()).hexdigest()
    return {"@context": CONTEXT, "@graph": [
        {"@id": "ro-crate-metadata.json", "@type": "CreativeWork", "conformsTo": {"@id": SPEC}, "about": {"@id": "./"}},
        {"@id": "./", "@type": "Dataset", "name": "n", "description": "d", "datePublished": "2026-12-22",
         "license": {"@id": "#license"}, "hasPart": [{"@id": "summary.csv"}]},
        {"@id": "#license", "@type": "CreativeWork", "name": "l"},
        {"@id": "#flatchute", "@type": "SoftwareApplication", "name": "flatchute"},
        {"@id": "#event-1", "@type": "CreateAction", "instrument": {"@id": "#flatchute"},
         "startTime": "2026-12-22T10:00:00+00:00", "endTime": "2026-12-22T10:01:00+00:00",
         "result": [{"@id": "summary.csv"}]},
        {"@id": "summary.csv", "@type": "File", "sha256": digest}]}


def problems(folder, crate):
    path = os.path.join(folder, "ro-crate-metadata.json")
    with open(path, "w") as f:
        json.dump(crate, f)
    return check(path)


def broken(crate, change):
    c = copy.deepcopy(crate)
    change({e["@id"]: e for e in c["@graph"]}, c)
    return c


def main():
    folder = tempfile.mkdtemp()
    crate = valid_crate(folder)
    found = problems(folder, crate)
    if found:
        sys.exit(f"crate check: a valid crate has problems: {found}")
    cases = {
        "@context is not the RO-Crate 1.1 context with the sha256 term": lambda e, c: c.update({"@context": "https://schema.org"}),
        "root data entity: license is required": lambda e, c: e["./"].pop("license"),
        "summary.csv: SHA-256 differs from the crate's": lambda e, c: e["summary.csv"].update({"sha256": "0" * 64}),
        "hasPart summary.csv has no entity in @graph": lambda e, c: c["@graph"].remove(e["summary.csv"]),
        "#event-1: result is required here": lambda e, c: e["#event-1"].pop("result"),
        "#event-1: endTime is not ISO 8601": lambda e, c: e["#event-1"].update({"endTime": "later"}),
        "duplicate @id in @graph": lambda e, c: c["@graph"].append(dict(e["#license"])),
    }
    for expected, change in cases.items():
        found = problems(folder, broken(crate, change))
        if expected not in found:
            sys.exit(f"crate check: expected {expected!r}, found {found}")
    os.remove(os.path.join(folder, "summary.csv"))
    if "summary.csv: not on disk" not in problems(folder, crate):
        sys.exit("crate check: a file missing from disk is not named")
    print(f"crate check: the valid crate passes; each of {len(cases) + 1} breakages is named")


if __name__ == "__main__":
    main()
