#!/usr/bin/python3
"""What the sensitivity campaign measured on the paper's check (pipeline/report/sensitivity_verdicts.py):
1. the verdicts as stated: branch (a realisation reaches the paper's value: k of n, seed 1 counted),
   moved (only a variant does), robust (neither), holds / varies (the row passes; every stand-in too /
   not), pending (nothing committed yet), the realisations' mean and spread;
2. on the committed campaigns, a stand-in is checked in place of the paper's run: the 17° row lists
   seed 2's own μ̂_W (its committed summary), the 18° ⟨I⟩ row seed 2's own ⟨I⟩, the 17° A/A_pred row its
   own Bagnold fit (its group's fits: a stand-in's per-run fit rows replace the paper run's), a row that
   reads several angles is read with the whole group in place (not the sweep's fitted laws), and a
   periodic cell's θ_min is the onset of its own sweep;
3. a claim the paper preset cannot test: a run agrees with a realisation when its regime label is the
   same and, flowing, μ̂_W lies within Table II's ±0.005 plus two standard errors of the difference; the
   claim holds when every run agrees with one, fails (naming the runs) when some run does not (the
   crystallisation claim holds when some run is ordered); on the
   committed campaigns every committed run of the claim's groups is judged; a run's packing is ordered
   when its interior crystal-like fraction (the local-order table) is 0.1 above the realisations' at its
   angle, or without those when its ν̄ exceeds close packing or its bulk layering is twice the
   realisations' largest.
Run by CTest: sensitivity_verdicts_check.py SOURCE_DIR."""
import os
import sys
import tomllib

root = os.path.abspath(sys.argv[1])
from pipeline.report.check_published import check, flowing  # noqa: E402
from pipeline.results import Results, read_summary  # noqa: E402
from pipeline.report.sensitivity_verdicts import CLAIM_WORDS, Verdicts  # noqa: E402

v = Verdicts.__new__(Verdicts)
v.seen, v.pending = {}, {}
v.seen["a"] = [("seed 2", "realisation", "0.30 ± 0.01", "pass"), ("k_n halved", "variant", "0.25", "FAIL")]
v.seen["b"] = [("seed 2", "realisation", "0.25", "FAIL"), ("low-energy start", "variant", "0.31", "pass")]
v.seen["c"] = [("seed 2", "realisation", "0.25", "FAIL"), ("seed 3", "realisation", "0.23", "FAIL (not steady)")]
v.seen["d"] = [("seed 2", "realisation", "layered", "pass")]
v.pending["e"] = ["seed2_a18"]
assert v.verdict("a", "0.27", "FAIL").startswith("**branch** (1 of 2 realisations reach it)"), v.verdict("a", "0.27", "FAIL")
assert v.verdict("b", "0.27", "FAIL").startswith("**moved** by low-energy start")
robust = v.verdict("c", "0.27 ± 0.001", "FAIL")
assert robust.startswith("**robust**") and "mean 0.25, spread (SD) 0.02 over 3 with seed 1" in robust, robust
assert v.verdict("d", "layered", "pass").startswith("**holds**")
assert v.verdict("a", "0.30", "pass").startswith("**varies**")
assert v.verdict("e", "x", "FAIL") == "pending (1 run to come: seed2_a18)"
assert v.verdict("f", "x", "FAIL") == ""
v.seen["g"] = [("seed 2", "realisation", "14°: +0.92 D; 15°: +0.88 D", "pass")]  # a value per angle: no mean
assert "mean" not in v.verdict("g", "14°: +0.97 D; 15°: +0.88 D", "pass")
print("verdicts: branch, moved, robust, holds, varies, pending as stated")

# A stand-in's per-run fit rows replace the paper's at its angle; none when its fit has none there.
import numpy as np  # noqa: E402
from pipeline.report.sensitivity_verdicts import with_rows_of  # noqa: E402
paper_fit = {"angle_deg": np.array([14.0, 16.0, 17.0]), "A": np.array([1.0, 2.0, 3.0])}
own_fit = {"angle_deg": np.array([16.0, 18.0]), "A": np.array([20.0, 40.0])}
got = with_rows_of(paper_fit, own_fit, 16)
assert list(got["angle_deg"]) == [14, 16, 17] and list(got["A"]) == [1, 20, 3], got
got = with_rows_of(paper_fit, {"angle_deg": np.array([18.0]), "A": np.array([40.0])}, 16.2)
assert list(got["angle_deg"]) == [14, 17] and list(got["A"]) == [1, 3], got
assert list(with_rows_of(paper_fit, None, 17)["A"]) == [1, 2]

with open(os.path.join(root, "data", "published.toml"), "rb") as f:
    pub = tomllib.load(f)
paper = Results(os.path.join(root, "data", "results", "paper"), os.path.join(root, "data", "runs", "paper", "manifest.csv"))
sens = Results(os.path.join(root, "data", "results", "sensitivity"),
               os.path.join(root, "data", "runs", "sensitivity", "manifest.csv"))
v = Verdicts(check, flowing, pub, paper, sens, os.path.join(root, "data", "sensitivity-questions.toml"))
v.measure()
seed2 = read_summary(os.path.join(sens.dir, "seed2_a17", "summary.csv"))["wall_friction"]
listed = dict((label, ours) for label, kind, ours, status in v.seen["μ̂_W at 17°"])
assert listed["seed 2"].startswith(f"{seed2[0]:.4g}"), (listed, seed2)
paper17 = read_summary(os.path.join(paper.dir, "a17", "summary.csv"))["wall_friction"]
assert f"{paper17[0]:.4g}" not in listed["seed 2"], "seed 2's row shows the paper run's value"
# The ⟨I⟩ row of 18° reads the stand-in's own ⟨I⟩ (not the main fit's point of seed 1).
inertial = read_summary(os.path.join(sens.dir, "seed2_a18", "summary.csv"))["mean_inertial_number"]
listed18 = dict((label, ours) for label, kind, ours, status in v.seen["⟨I⟩ at 18° on the convective law"])
assert listed18["seed 2"].startswith(f"⟨I⟩ {inertial[0]:.3f}"), (listed18, inertial)
# A per-run fit row (the run's Bagnold fit) is the stand-in's own, from its group's fits.
from pipeline.results import read_table  # noqa: E402
bag = read_table(os.path.join(sens.dir, "fits-seed2", "bagnold.csv"))
ratio = bag["A_ratio"][[round(a) for a in bag["angle_deg"]].index(17)]
listed_a = dict((label, ours) for label, kind, ours, status in v.seen["A/A_pred at 17°"])
assert listed_a["seed 2"].startswith(f"{ratio:.4g}"), (listed_a, ratio)
main17 = read_table(os.path.join(paper.dir, "fits-main", "bagnold.csv"))["A_ratio"]
assert not any(listed_a["seed 2"].startswith(f"{x:.4g}") for x in main17), "seed 2's row shows a paper run's fit"
# The rows that read several angles, with a whole group in place of the paper's runs: seed 4's slow 16°
# makes μ̂_W fall from 14° to 16°; the laws fitted over the sweep are not refitted, so not read; a row
# that does not read the group's angles (21–23° only) is not read either.
across = dict((label, (ours, status)) for label, kind, ours, status in v.seen["μ̂_W never decreases with θ"])
assert across["seed 4"][0].startswith("least step -") and across["seed 4"][1].startswith("FAIL"), across
assert "seed 2" not in dict((x[0], x) for x in v.seen.get("μ(I) convective mu_s", [])), v.seen.get("μ(I) convective mu_s")
# ν̄(⟨I⟩)'s row reads both the points (which a seed changes) and the sweep's fitted slope (not refitted):
# not read, rather than a seed's points beside seed 1's slope.
nu_row = "ν̄(⟨I⟩) unidirectional: decreasing, linear"
assert "seed 2" not in dict((x[0], x) for x in v.seen.get(nu_row, [])), v.seen.get(nu_row)
assert "seed 2" not in dict((x[0], x) for x in v.seen.get("not yet steady after 3 m (21–23°)", []))
cells = [x for x in v.seen["θ_min, periodic y (°): the paper's small periodic cell"] if x[0] == "periodic cell L = W = 10 D"]
committed = sorted(round(a) for n, g, a, s in sens.runs if g == "cell10" and s is not None)
assert cells and cells[0][2].endswith(f"(runs at {committed[0]}–{committed[-1]}°)"), (cells, committed)
print(f"stand-ins checked in place of the paper's runs: seed 2 at 17° {listed['seed 2']}, the 10 D cell {cells[0][2]}")

v = Verdicts.__new__(Verdicts)
v.flowing, v.pub, v.seen, v.pending, v.claim_words = flowing, pub, {}, {}, {}
run = lambda label, mu, error: {"regime": (0.0, 0.0, label), "wall_friction": (mu, error, "")}
layered = "unidirectional-layered"
assert v.same_state(run(layered, 0.290, 0.003), run(layered, 0.276, 0.004))  # 0.014 within 0.005 + 2 × 0.005
assert not v.same_state(run(layered, 0.292, 0.003), run(layered, 0.276, 0.004))  # 0.016 beyond it
assert not v.same_state(run("convective", 0.276, 0.003), run(layered, 0.276, 0.004))  # the label differs
assert v.same_state(run("stopped", float("nan"), 0.0), run("stopped", float("nan"), 0.0))
v.seen["c1"] = [("r1 (16°)", "claim", "layered: as seed 1", "pass"), ("r2 (17°)", "claim", "layered, unlike seed 1", "FAIL")]
v.seen["c2"] = [("r1 (16°)", "claim", "layered: as seed 1", "pass")]
v.pending["c2"] = ["r3"]
assert v.verdict("c1", "", "untested").startswith("**fails** (1 of 2 runs as a realisation): r1 (16°)")
assert v.verdict("c2", "", "untested") == "**holds** (1 of 1 runs as a realisation): r1 (16°) layered: as seed 1 (1 run to come: r3)"
v.claim_words["c1"] = CLAIM_WORDS["ordered"]  # crystallised blocks: some run suffices
assert v.verdict("c1", "", "untested").startswith("**holds** (1 of 2 runs ordered)")
# The ordered test without a local-order table: ν̄ above close packing, or the bulk's layering twice the
# realisations' largest.
packing = lambda nu, layering: {"bulk_packing_fraction": (nu, 0.001, ""), "layering": (layering, 0.001, "")}
v.realisation_runs = lambda angle, against: [("seed 1", "a16", packing(0.60, 0.10)), ("seed 2", "seed2_a16", packing(0.61, 0.12))]
spec = {"close_packing": 0.64, "layering_factor": 2.0}
assert v.ordered("r", packing(0.645, 0.10), 16, spec)[1] == "pass"  # denser than random close packing
assert v.ordered("r", packing(0.62, 0.24), 16, spec)[1] == "pass"  # layered through the bulk: 2 × 0.12
seen, status = v.ordered("r", packing(0.62, 0.23), 16, spec)
assert status == "FAIL" and seen.endswith("layering up to 0.120): not ordered"), seen
# With one: the run's interior crystal-like fraction (mean over its snapshots) against the realisations'
# that the table has, whatever ν̄ and layering say; a run the table has without a realisation falls back.
import tempfile  # noqa: E402
with tempfile.TemporaryDirectory() as scratch:
    table = os.path.join(scratch, "local-order.csv")
    with open(table, "w") as f:
        f.write("run,snapshot,time,interior_crystal_fraction\n# units: -,-,sqrt(D/g),1\n"
                "a16,s0,100,0.1\na16,s1,400,0.55\na16,s2,600,0.61\nr,s1,0,0.70\nr,s2,50,0.69\nlow,s1,0,0.67\n"
                "alone,s1,0,0.9\n")
    # An absolute path (os.path.join keeps it); a16's row at t = 100 is older than its last 200 time units.
    spec |= {"local_order": table, "crystal_excess": 0.1, "order_window": 200.0}
    seen, status = v.ordered("r", packing(0.60, 0.10), 16, spec)
    assert status == "pass" and seen.startswith("interior crystal-like fraction 0.695 (seed 1: 0.580;"), seen
    assert v.ordered("low", packing(0.645, 0.30), 16, spec)[1] == "FAIL"  # 0.67 < 0.58 + 0.1: ν̄ not read
    v.realisation_runs = lambda angle, against: [("seed 1", "a21", packing(0.47, 0.01))]
    seen, status = v.ordered("alone", packing(0.46, 0.015), 21, spec)
    assert status == "FAIL" and "interior crystal-like fraction 0.900, none of a realisation at 21°" in seen, seen
v = Verdicts(check, flowing, pub, paper, sens, os.path.join(root, "data", "sensitivity-questions.toml"))
v.measure_claims()
for key, spec in v.claims.items():
    judged = {label.split()[0] for label, kind, ours, status in v.seen.get(f"{key.replace('_', ' ')}: not tested by the preset", [])}
    runs = {n for n, g, a, s in sens.runs if g in spec["groups"] and s is not None}
    assert judged == runs, (key, judged, runs)
print("claims the paper preset cannot test: agreement with a realisation as stated; every committed run judged")
