"""What the sensitivity campaign measured on each row of the paper's check (issue 38, docs/sensitivity.md).

Each committed run of data/results/sensitivity stands in for a run of the paper campaign
(data/sensitivity-questions.toml): a seed for the same angle of the side-wall sweep, a setup variant for
an angle or a whole sweep. The paper's check (check_published.check) is made again with that run in
place of the paper's, so every row is measured by the one definition the table already uses; the rows
the run bears on are read off. A row then gets, over the paper's run (seed 1) and the stand-ins:
the values of the realisations (their mean ± spread when numbers), of each variant, and a verdict:
- **branch**: some realisation reaches the paper's value (k of n: the odds of the paper's branch);
- **moved**: no realisation does, a named variant does (by how much, when numbers);
- **robust**: neither does: the spread of the realisations and the variants stay off the paper's value;
- **holds**: the paper's row passes and every stand-in too; **varies**: it passes, some stand-in fails;
- **pending**: no stand-in is committed yet (the runs to come are named).
A claim the paper preset cannot test (the rows "KEY: not tested by the preset", questions.toml
[claim.KEY]) is tested here: **holds** when every run of its groups is in a state that a realisation
of the drop reaches at its angle, **fails** when some run is not (named, with the state it is in); the
claim that ±0.7 % polydispersity crystallises the flow holds when some run's packing is ordered.
A sweep's θ_min is the onset (pipeline/report/onset.py) of the group's own runs (with the paper's, when the
group extends its sweep), judged against the paper's range as the table judges θ_min.
"""
import math
import os
import re
import tomllib

import numpy as np

from pipeline import ROOT
from pipeline.report.onset import onset
from pipeline.results import Results, records

NUMBER = re.compile(r"[-+]?\d+(?:\.\d*)?(?:e[-+]?\d+)?")


# The fit tables with a row per run (flatchute-fit: each run's Bagnold fit, its point of μ(⟨I⟩)): a
# stand-in's rows are its own, from its group's fits. The laws fitted over a sweep are not fitted again.
PER_RUN_FITS = ("bagnold", "mu_i_points")


class Substituted(Results):
    """The paper's results with some runs replaced: `runs` as Results.runs; a run's tables are read from
    the directory of the results it came from (one cache for every substitution), its per-run fit rows
    from its own group's fits (`own_group`: run name -> its group in its own campaign); a run without a
    summary has none."""

    def __init__(self, paper, runs, home, cache, own_group):
        self.dir, self.runs, self._home, self._tables, self._own = paper.dir, runs, home, cache, own_group

    def table(self, run, name):
        return Results.table(self._home[run], run, name)

    def fits(self, group):
        """A sweep's fitted laws: the paper's, unless a stand-in is among its runs (then none: the laws were
        fitted to the paper's runs, and are not fitted again here)."""
        paper = self._home[None]
        return {} if any(g == group and self._home[run] is not paper for run, g, _, _ in self.runs) else paper.fits(group)

    def fit_table(self, group, name):
        paper = self._home[None]
        table = paper.fit_table(group, name)
        if table is None or name not in PER_RUN_FITS:
            return table
        for run, g, angle, summary in self.runs:
            if g == group and (summary is None or self._home[run] is not paper):  # taken away, or a stand-in
                own = None if summary is None else self._home[run].fit_table(self._own[run], name)
                table = with_rows_of(table, own, angle)
        return table


def with_rows_of(table, other, angle):
    """`table` (column -> array, a row per run by angle_deg) with its rows at `angle` replaced by `other`'s
    there (none when `other` has none: the stand-in's fit left it out, e.g. a pile at rest)."""
    keep = np.round(table["angle_deg"]) != round(angle)
    take = np.round(other["angle_deg"]) == round(angle) if other is not None else np.zeros(0, bool)
    rows = {k: np.concatenate([v[keep], other[k][take] if other is not None else v[:0]]) for k, v in table.items()}
    order = np.argsort(rows["angle_deg"], kind="stable")
    return {k: v[order] for k, v in rows.items()}


def replaced(paper, group, runs, whole=False):
    """paper's run list with `group`'s runs at the angles of `runs` (name, angle, summary) replaced by them,
    or with `whole`, all of `group`'s runs."""
    kept = [r for r in paper.runs if r[1] != group or (not whole and all(round(r[2]) != round(a) for _, a, _ in runs))]
    return kept + [(name, group, angle, summary) for name, angle, summary in runs]


# A claim's verdict, by its test: (what the runs that pass it are, whether it holds when every run passes
# or when one does). A state the setup cannot change holds for every run; the claim that ±0.7 %
# polydispersity crystallises the flow (why the paper takes 10 %) holds when some run is ordered.
CLAIM_WORDS = {None: ("as a realisation", all), "ordered": ("ordered", any)}


def state(s):
    """A run's state in a few words: its regime label and, flowing, μ̂_W ± its error."""
    label, (mu, error) = s["regime"][2], s["wall_friction"][:2]
    return label if label == "stopped" else f"{label}, μ̂_W {mu:.3f} ± {error:.3f}"


def row_value(text):
    """The number a row reads (its first), or None: none in it, or one per angle ("14°: …; 15°: …")."""
    m = NUMBER.search(text or "")
    return float(m.group()) if m and "°:" not in text else None


class Verdicts:
    """`check(pub, results)` → the table (check_published.check), `flowing(summary)` → whether the run flows:
    the check's own definitions, passed in (this module is the check's helper, not its importer)."""

    def __init__(self, check, flowing, pub, paper, sensitivity, questions_path):
        with open(questions_path, "rb") as f:
            q = tomllib.load(f)
        self.check, self.flowing = check, flowing
        self.pub, self.paper, self.sens = pub, paper, sensitivity
        self.groups, self.sweeps, self.claims = q["group"], q["sweep"], q.get("claim", {})
        self.home = {r[0]: paper for r in paper.runs} | {r[0]: sensitivity for r in sensitivity.runs} | {None: paper}
        self.own_group = {r[0]: r[1] for r in paper.runs + sensitivity.runs}
        self.cache = {}
        self.paper_rows = None  # the paper campaign's own rows (rows_of its runs), once needed
        self.seen = {}  # quantity -> [(label, kind, ours, status)]
        self.pending = {}  # quantity -> [run names to come]
        self.claim_words = {}  # quantity -> CLAIM_WORDS of its test

    def rows_of(self, runs):
        """check() with `runs` in place of the paper's: {quantity: (ours, status)}."""
        table = self.check(self.pub, Substituted(self.paper, runs, self.home, self.cache, self.own_group))
        return {r[0]: (r[2], r[4]) for r in table.rows}

    def note(self, quantity, label, kind, ours, status):
        self.seen.setdefault(quantity, []).append((label, kind, ours, status))

    def measure(self):
        for group, spec in self.groups.items():
            runs = [(n, a, s) for n, g, a, s in self.sens.runs if g == group and s is not None]
            waiting = [n for n, g, a, s in self.sens.runs if g == group and s is None]
            target = spec["stands_for"]
            angle_rows = (lambda a: [f"regime at {a}°", f"μ̂_W at {a}°", f"kinetic energy at {a}° (mgD)",
                                     f"⟨I⟩ at {a}° on the convective law", f"A/A_pred at {a}°",
                                     f"V_s fitted against measured at {a}°"] +
                          [f"⟨I⟩ at {a}° from the paper's {law} law at its μ" for law in ("unidirectional", "convective")]) \
                if target == "main" else (lambda a: [r for r in self.sweeps[target].get("rows", []) if f" at {a}°" in r])
            for name, angle, summary in runs:
                got = self.rows_of(replaced(self.paper, target, [(name, angle, summary)]))
                label = spec["label"] if target == "main" else f"{spec['label']} ({name})"
                for quantity in angle_rows(round(angle)):
                    if quantity in got:
                        self.note(quantity, label, spec["kind"], *got[quantity])
            for name in waiting:
                a = round(next(r[2] for r in self.sens.runs if r[0] == name))
                for quantity in angle_rows(a):
                    self.pending.setdefault(quantity, []).append(name)
            if target != "main":
                self.measure_sweep(group, spec, runs, waiting)
            elif runs:
                self.measure_across_angles(spec, runs, angle_rows)

    def measure_across_angles(self, spec, runs, angle_rows):
        """The rows of the side-wall sweep that read several angles (monotonic trends, ranges, the
        transition), with all of a group's runs in place of the paper's at their angles: noted for the rows
        that read those angles (they change when the paper's runs there are taken away), not the per-angle
        rows (read run by run above) nor those of the sweep's fitted laws (not refitted: untested here)."""
        angles = {round(a) for _, a, _ in runs}
        single = {q for a in angles for q in angle_rows(a)}
        if self.paper_rows is None:
            self.paper_rows = self.rows_of(self.paper.runs)
        base = self.paper_rows
        without = self.rows_of([(n, g, a, None if g == "main" and round(a) in angles else s) for n, g, a, s in self.paper.runs])
        got = self.rows_of(replaced(self.paper, "main", runs))
        for quantity, (ours, status) in got.items():
            if quantity not in single and without.get(quantity) != base.get(quantity) and status.split()[0] not in ("missing", "untested"):
                self.note(quantity, spec["label"], spec["kind"], ours, status)

    def measure_sweep(self, group, spec, runs, waiting):
        sweep = self.sweeps[spec["stands_for"]]
        whole = [r for r in sweep.get("rows", []) if " at " not in r]
        for quantity in whole if waiting else []:
            self.pending.setdefault(quantity, []).extend(waiting)
        if runs and whole:
            got = self.rows_of(replaced(self.paper, spec["stands_for"], runs, whole=not spec.get("joins", False)))
            for quantity in whole:
                if quantity in got:
                    self.note(quantity, spec["label"], spec["kind"], *got[quantity])
        if "theta_min" in sweep:
            quantity = sweep["theta_min"]
            if waiting or not runs:
                self.pending.setdefault(quantity, []).extend(waiting)
            if runs:
                swept = [(a, self.flowing(s)) for _, a, s in runs]
                if spec.get("joins"):
                    swept += [(a, self.flowing(s)) for _, g, a, s in self.paper.runs
                              if g == spec["stands_for"] and s is not None and all(round(a) != round(b) for b, _ in swept)]
                o = onset(swept)
                low, high, tolerance = self.theta_min_range(spec["stands_for"])
                ok = o.verdict(low, high, tolerance)
                status = "pass" if ok else ("FAIL" if ok is False else "untested")
                span = f"{min(a for a, _ in swept):g}–{max(a for a, _ in swept):g}°"
                self.note(quantity, spec["label"], spec["kind"], f"θ_min {o.text()} (runs at {span})", status)

    def measure_claims(self):
        """Each claim of questions.toml [claim.KEY] against its groups' committed runs."""
        for key, spec in self.claims.items():
            quantity = f"{key.replace('_', ' ')}: not tested by the preset"
            runs = [(n, a, s) for n, g, a, s in self.sens.runs if g in spec["groups"]]
            self.pending[quantity] = [n for n, _, s in runs if s is None]
            self.claim_words[quantity] = CLAIM_WORDS[spec.get("test")]
            for name, angle, summary in ((n, a, s) for n, a, s in runs if s is not None):
                if spec.get("test") == "ordered":
                    self.note(quantity, f"{name} ({angle:g}°)", "claim", *self.ordered(name, summary, angle, spec))
                    continue
                refs = self.realisations(angle, spec["against"])
                like = [label for label, r in refs if self.same_state(summary, r)]
                status = "pass" if like else "FAIL"
                seen = f"{state(summary)}: as {', '.join(like)}" if like else \
                    f"{state(summary)}, unlike {'; '.join(f'{label} ({state(r)})' for label, r in refs) or 'no realisation'}"
                self.note(quantity, f"{name} ({angle:g}°)", "claim", seen, status)

    def realisations(self, angle, against):
        """[(label, summary)]: the paper campaign's run at `angle` (seed 1), and with "realisations" the
        seeds groups' runs there too."""
        return [(label, s) for label, _, s in self.realisation_runs(angle, against)]

    def realisation_runs(self, angle, against):
        """[(label, run name, summary)] of realisations(angle, against)."""
        at = lambda a: round(a) == round(angle)
        refs = [("seed 1", n, s) for n, _, a, s in self.paper.group("main") if at(a)]
        if against == "realisations":
            refs += [(spec["label"], n, s) for g, spec in self.groups.items() if spec["kind"] == "realisation" and
                     spec["stands_for"] == "main" for n, _, a, s in self.sens.group(g) if at(a)]
        return refs

    def ordered(self, name, s, angle, spec):
        """(what was measured, status) of the test that a run's packing is ordered (crystallised blocks).
        With the local order of its snapshots and of a realisation's at its angle (`local_order`, made by
        `make local-order`): its interior crystal-like fraction over its last `order_window` time units at
        least `crystal_excess` above the realisations'. Without: its bulk packing fraction ν̄ above random
        close packing (`close_packing`: no disordered packing of nearly equal spheres is denser), or the
        layering of its bulk ν(z) `layering_factor` times the largest of the realisations at its angle
        (crystal planes through the bulk, not only at the base)."""
        runs = self.realisation_runs(angle, "realisations")
        refs, order = [(label, r) for label, _, r in runs], self.local_order(spec)
        known = [(label, order[r]) for label, r, _ in runs if r in order]
        if name in order and known:
            most = max(known, key=lambda x: x[1])
            ordered = order[name] >= most[1] + spec["crystal_excess"]
            return (f"interior crystal-like fraction {order[name]:.3f} ({most[0]}: {most[1]:.3f}; "
                    f"{spec['local_order']}): {'ordered' if ordered else 'not ordered'}"), "pass" if ordered else "FAIL"
        nu, layers = s["bulk_packing_fraction"][0], s["layering"][0]
        most = max(r["layering"][0] for _, r in refs) if refs else math.nan
        ordered = nu > spec["close_packing"] or layers >= spec["layering_factor"] * most
        local = f"; interior crystal-like fraction {order[name]:.3f}, none of a realisation at {angle:g}°" \
            if name in order else ""
        seen = (f"ν̄ {nu:.3f}, layering {layers:.3f} (the {len(refs)} realisations: ν̄ "
                f"{min(r['bulk_packing_fraction'][0] for _, r in refs):.3f}–{max(r['bulk_packing_fraction'][0] for _, r in refs):.3f}, "
                f"layering up to {most:.3f}){local}: {'ordered' if ordered else 'not ordered'}") if refs else \
            f"ν̄ {nu:.3f}, layering {layers:.3f}{local}: {'ordered' if ordered else 'not ordered'} (no realisation at {angle:g}°)"
        return seen, "pass" if ordered else "FAIL"

    def local_order(self, spec):
        """run name -> mean interior crystal-like fraction of its snapshots of the last `order_window` time
        units in the table `local_order` (a path from the project's root; none when the spec names none or
        the table is absent)."""
        path = os.path.join(ROOT, spec["local_order"]) if "local_order" in spec else None
        if not path or not os.path.exists(path):
            return {}
        rows = {}
        for r in records(path):
            rows.setdefault(r["run"], []).append((float(r["time"]), float(r["interior_crystal_fraction"])))
        late = {run: [f for t, f in v if t >= max(t for t, _ in v) - spec["order_window"]] for run, v in rows.items()}
        return {run: sum(v) / len(v) for run, v in late.items()}

    def same_state(self, s, r):
        """Whether run s is in the state of run r: the same regime label and, flowing, μ̂_W within the
        precision of Table II plus two standard errors of the difference."""
        if s["regime"][2] != r["regime"][2]:
            return False
        if not self.flowing(s):
            return True
        w = self.pub["wall_friction"]
        (a, ea), (b, eb) = s["wall_friction"][:2], r["wall_friction"][:2]
        return abs(a - b) <= w["rounding"] + w["sigmas"] * math.hypot(ea, eb)

    def theta_min_range(self, sweep):
        if sweep == "periodic_y":
            p = self.pub["periodic_y"]
            return p["theta_min_low"], p["theta_min_high"], 0.5
        b = self.pub[sweep]
        return b["theta_min"], b["theta_min"], b["tolerance"]

    def verdict(self, quantity, paper_ours, paper_status):
        """The sensitivity cell of one row of the paper's table ('' when no group bears on it)."""
        seen, pending = self.seen.get(quantity, []), self.pending.get(quantity, [])
        if not seen and not pending:
            return ""
        to_come = f" ({len(pending)} run{'s' * (len(pending) > 1)} to come: {', '.join(pending)})" if pending else ""
        if not seen:
            return f"pending{to_come}"
        passes = lambda status: status.split()[0] == "pass"
        tested = [x for x in seen if x[1] == "claim"]
        if tested:
            passed, holds = self.claim_words.get(quantity, CLAIM_WORDS[None])
            count = sum(passes(x[3]) for x in tested)
            held = holds(passes(x[3]) for x in tested)
            word = f"**{'holds' if held else 'fails'}** ({count} of {len(tested)} runs {passed})"
            return f"{word}: " + "; ".join(f"{x[0]} {x[2]}" for x in tested) + to_come
        real = [x for x in seen if x[1] == "realisation"]
        if real:
            real = [("seed 1", "realisation", paper_ours, paper_status)] + real
        variants = [x for x in seen if x[1] == "variant"]
        parts = []
        if real:
            values = [v for v in (row_value(x[2]) for x in real) if v is not None]
            spread = ""
            if len(values) == len(real) and len(values) >= 2:
                mean = sum(values) / len(values)
                sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))
                spread = f"; mean {mean:.4g}, spread (SD) {sd:.2g} over {len(values)} with seed 1"
            parts.append("realisations: " + "; ".join(f"{x[0]} {x[2]} ({x[3]})" for x in real) + spread)
        if variants:
            parts.append("variants: " + "; ".join(f"{x[0]}: {x[2]} ({x[3]})" for x in variants))
        reached_real = [x for x in real if passes(x[3])]
        reached_var = [x for x in variants if passes(x[3])]
        if paper_status.split()[0] == "pass":
            word = "**holds**" if all(passes(x[3]) for x in real + variants) else "**varies**"
        elif reached_real:
            word = f"**branch** ({len(reached_real)} of {len(real)} realisations reach it)"
        elif reached_var:
            word = "**moved** by " + ", ".join(x[0] for x in reached_var)
        else:
            word = "**robust**"
        return f"{word}: " + "; ".join(parts) + to_come
