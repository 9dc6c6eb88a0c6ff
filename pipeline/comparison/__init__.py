"""flatchute beside LAMMPS (make compare-lammps, docs/fidelity.md): the paper's contact model as LAMMPS
takes it, read from a resolved flatchute config (lammps_model), the runs from the same states (runner,
`python3 -m pipeline.comparison.runner`), their names (names) and the report (report)."""
