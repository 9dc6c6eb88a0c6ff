"""Reading a preset's results (analysis summaries and fits): shared by summary.py and check_published.py."""
import csv
import os


def read_summary(path):
    """quantity -> (value, error, note) of a flatchute summary/fits CSV."""
    with open(path) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    return {r[0]: (float(r[1]), float(r[2]), r[4]) for r in rows[1:]}


class Results:
    def __init__(self, results_dir, manifest):
        self.dir = results_dir
        self.runs = []  # (name, group, angle, summary or None)
        with open(manifest) as f:
            for row in csv.DictReader(f):
                path = os.path.join(results_dir, row["name"], "summary.csv")
                s = read_summary(path) if os.path.exists(path) else None
                self.runs.append((row["name"], row["group"], float(row["angle_deg"]), s))

    def group(self, name):
        return sorted([r for r in self.runs if r[1] == name and r[3] is not None], key=lambda r: r[2])

    def fits(self, group):
        path = os.path.join(self.dir, f"fits-{group}", "fits.csv")
        return read_summary(path) if os.path.exists(path) else {}
