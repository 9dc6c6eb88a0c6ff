"""Reading flatchute's CSV tables (analysis summaries and tables, fits, series, cost, a preset's
manifest.csv): one reader for every program of the pipeline and the figures."""
import csv
import gzip
import math
import os


def opened(path):
    """A table as text: PATH, or PATH.gz as campaign-commit commits a table over 2 MiB."""
    return gzip.open(path + ".gz", "rt") if not os.path.exists(path) and os.path.exists(path + ".gz") else open(path)


def rows(path):
    """Its rows as lists of strings, the header first, '#' lines (units, provenance) skipped."""
    with opened(path) as f:
        return list(csv.reader(line for line in f if not line.startswith("#")))


def records(path):
    """Its rows as {column: string}."""
    header, *data = rows(path)
    return [dict(zip(header, r)) for r in data]


def thread_seconds(cost_row):
    """A run's measured time on one thread, from its cost.csv row: the CPU seconds its threads used, or
    in a file without them its core-seconds (each segment's wall seconds times its threads: a pause, or a
    core shared with a third run, counted in), or its wall seconds in a file written before those (one
    thread). A core's second buys the same work on one thread beside another run as a run's second
    thread (two H̃ = 20 runs side by side did 1.75 times one alone's work, one of them on both cores 1.77
    times: docs/performance.md)."""
    for column in ("cpu_seconds", "core_seconds", "wall_seconds"):
        value = float(cost_row.get(column) or "nan")
        if math.isfinite(value):
            return value
    raise ValueError("a cost.csv row with no wall_seconds")


def read_summary(path):
    """quantity -> (value, error, note) of a flatchute summary/fits CSV."""
    return {r[0]: (float(r[1]), float(r[2]), r[4]) for r in rows(path)[1:]}


def read_table(path):
    """column name -> numpy array of a flatchute CSV table."""
    import numpy as np
    header, *data = rows(path)
    return {name: np.array([float(r[k]) for r in data]) for k, name in enumerate(header)}


class Results:
    def __init__(self, results_dir, manifest):
        self.dir = results_dir
        self.runs = []  # (name, group, angle, summary or None)
        for row in records(manifest):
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
