#!/usr/bin/python3
"""The RO-Crate `make crate` writes, read by a JSON-LD processor (issue 42): expanded by pyld
(python3-pyld) offline, the RO-Crate 1.1 context served from tests/data/jsonld/ (the published
context, CC0), every property of every entity survives expansion (a term no context defines is
dropped: sha256 was, from all 194 files), every file keeps its SHA-256 as http://schema.org/sha256,
and no lock file is listed as a result. On a crate of the smoke pipeline's event log, made here.
Exit 77 (skipped) when pyld is not installed. Run by CTest: crate_jsonld_check.py BUILD_DIR."""
import json
import os
import subprocess
import sys
import tempfile

try:
    from pyld import jsonld
except ImportError:
    print("pyld (python3-pyld) is not installed: skipped (make test-clients installs it)")
    sys.exit(77)

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.abspath(os.path.join(here, "..", ".."))
build = os.path.abspath(sys.argv[1])
CONTEXTS = {"https://w3id.org/ro/crate/1.1/context": os.path.join(root, "tests", "data", "jsonld", "ro-crate-1.1-context.jsonld")}


def offline_loader(url, options=None):
    """The documents a crate names, from disk: nothing is fetched."""
    if url not in CONTEXTS:
        raise jsonld.JsonLdError(f"not available offline: {url}", "jsonld.LoadDocumentError", code="loading document failed")
    with open(CONTEXTS[url]) as f:
        return {"contentType": "application/ld+json", "contextUrl": None, "documentUrl": url, "document": json.load(f)}


# A log of real steps: the smoke preset's (a small pipeline of its own when the tests have not made one).
log = os.path.join(build, "events-smoke.jsonl")
if not os.path.exists(log):
    work = tempfile.mkdtemp()
    log = os.path.join(work, "events.jsonl")
    out = os.path.join(work, "out.txt")
    subprocess.run([sys.executable, "-m", "pipeline.provenance.step", "--log", log, "--name", "t",
                    "--binaries", os.path.join(build, "bin"), "--out", out, "--", "sh", "-c", f"echo x > {out}"],
                   check=True, capture_output=True)
crate_path = os.path.join(tempfile.mkdtemp(), "ro-crate-metadata.json")
subprocess.run([sys.executable, "-m", "pipeline.provenance.crate", "--log", log, "--out", crate_path],
               check=True, capture_output=True)
crate = json.load(open(crate_path))
expanded = jsonld.expand(crate, {"documentLoader": offline_loader, "base": "file:///crate/"})
by_id = {e["@id"]: e for e in expanded}
dropped = []
for entity in crate["@graph"]:
    full = by_id.get(jsonld.prepend_base("file:///crate/", entity["@id"]), by_id.get(entity["@id"]))
    if full is None:
        dropped.append(f"{entity['@id']}: the whole entity")
        continue
    kept = len([k for k in full if k not in ("@id", "@type")])
    given = len([k for k in entity if k not in ("@id", "@type")])
    if kept != given:
        dropped.append(f"{entity['@id']}: {given - kept} of its {given} properties")
assert not dropped, "expansion dropped: " + "; ".join(dropped[:5])
files = [e for e in crate["@graph"] if e.get("@type") == "File"]
sha = "http://schema.org/sha256"
expanded_files = [e for e in expanded if "http://schema.org/MediaObject" in e.get("@type", [])]
assert len(expanded_files) == len(files) and all(sha in e for e in expanded_files), "a file lost its SHA-256"
assert not [f["@id"] for f in files if f["@id"].endswith((".lock", ".tmp"))], "a lock or temporary file is a result"
print(f"crate: {len(crate['@graph'])} entities expanded offline by pyld with every property kept; "
      f"{len(files)} files, each with its SHA-256 as {sha}; no lock file among them")
