"""flatchute's pipeline, as one Python package (run its programs from the repository's root, as Make
does, with `/usr/bin/python3 -m pipeline.PACKAGE.MODULE`; Make sets PYTHONPATH to the root):

- results: the one reader of flatchute's tables (CSV, .csv.gz, summaries, fits, manifests);
- make_runs: a preset (data/presets/NAME.toml) into one run description a run;
- provenance: the event log and its steps, committed results against their hashes, the audits, the
  RO-Crate;
- campaign: a preset's runs in resumable segments on this machine or Slurm, their status, commit
  and cost model;
- comparison: flatchute beside LAMMPS from the same states (make compare-lammps) and its report;
- report: the published-number check, its claims and the sensitivity verdicts, the summaries;
- bench: make bench, flatchute and LAMMPS side by side.
"""
import os

#: The repository's root: every path the pipeline names is under it.
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
