"""When the simulation calls a pile at rest (sim/average/steady_state.hpp, docs/analysis.md): its mean
kinetic energy per grain (mgD) below REST_KINETIC_ENERGY, and its mean distance along x grown by less than
0.01 D, over the rest interval. tests/pipeline/campaign_status_check.py holds these to the simulation's."""
REST_KINETIC_ENERGY = 1e-5
LONGEST_REST_INTERVAL = 20.0


def rest_interval(steady_interval):
    """sqrt(D/g): 20 time units, or the steady-state test's interval when that is shorter."""
    return min(steady_interval, LONGEST_REST_INTERVAL)
