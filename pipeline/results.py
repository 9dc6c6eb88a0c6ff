"""Reading a preset's results (analysis summaries, tables and fits): shared by summary.py and check_published.py."""
import csv
import gzip
import os


def read_summary(path):
    """quantity -> (value, error, note) of a flatchute summary/fits CSV."""
    with open(path) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    return {r[0]: (float(r[1]), float(r[2]), r[4]) for r in rows[1:]}


def read_table(path):
    """A flatchute CSV table (NAME.csv, or NAME.csv.gz as campaign-commit commits one over 2 MiB): '#'
    lines skipped, then a header; returns name -> numpy array."""
    import numpy as np
    opened = open(path) if os.path.exists(path) or not os.path.exists(path + ".gz") else gzip.open(path + ".gz", "rt")
    with opened as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    return {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}


class Results:
    def __init__(self, results_dir, manifest):
        self.dir = results_dir
        self.runs = []  # (name, group, angle, summary or None)
        with open(manifest) as f:
            for row in csv.DictReader(f):
                path = os.path.join(results_dir, row["name"], "summary.csv")
                s = read_summary(path) if os.path.exists(path) else None
                self.runs.append((row["name"], row["group"], float(row["angle_deg"]), s))
        self._tables = {}

    def group(self, name):
        return sorted([r for r in self.runs if r[1] == name and r[3] is not None], key=lambda r: r[2])

    def table(self, run, name):
        """RUN's table NAME (profile_z, profile_y, map_yz, wall_z, energy), read once."""
        key = (run, name)
        if key not in self._tables:
            self._tables[key] = read_table(os.path.join(self.dir, run, f"{name}.csv"))
        return self._tables[key]

    def fits(self, group):
        path = os.path.join(self.dir, f"fits-{group}", "fits.csv")
        return read_summary(path) if os.path.exists(path) else {}

    def fit_table(self, group, name):
        path = os.path.join(self.dir, f"fits-{group}", f"{name}.csv")
        return read_table(path) if os.path.exists(path) else None
