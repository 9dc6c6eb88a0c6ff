"""The names of the LAMMPS comparison's runs (make compare-lammps, docs/fidelity.md): how its runner
(runner.py) and its report (report.py) both label them."""

NAMES = {"flatchute": "flatchute default", "lammps": "flatchute, LAMMPS's readings", "lammps-code": "LAMMPS 20220106",
         "only-sliding_spring": "LAMMPS's sliding rule alone", "only-damping": "LAMMPS's damping alone",
         "only-dashpot_velocity": "LAMMPS's dashpot velocity alone", "only-spring_turn": "LAMMPS's spring turn alone"}


def label(r):
    return "lammps-code" if r["code"] == "lammps" else r["model"]


def start_name(state):
    """settled-s1 → pack s1, developed-21 → developed."""
    return state.replace("settled-", "pack ").replace("developed-21", "developed")
