"""The steepest slope a stance can hold: the force problem's feasibility LP
on the belief's stance, searched over the slope's angle.

A slope is held when the belief's stance on it (``NominalModel`` on
``Slope(angle, heading)``; level, or parallel to it with ``trunk_attitude``
"terrain") has admissible foot forces balancing its weight
and each peak of the push: the friction polyhedron about the slope's normal,
the per-foot bounds and, where they can bind, the actuators' torque rows at
the stance. The set of held angles is an interval from 0 (a steeper slope
only tilts the weight further from every foot's normal), so bisection finds
its end. Results of the slope sweep are stated as fractions of it.
"""

import copy

import numpy as np

from quad_drake.forces.distribution import ForceDistributionProblem, is_resistible
from quad_drake.forces.optimizer import initial_wrench_problem
from quad_drake.forces.torque_limits import LegStatics
from quad_drake.terrain import Slope
from quad_drake.conventions import rpy_of_rotation

# The search's resolution (degrees) and its upper end (Slope's limit).
RESOLUTION_DEG = 0.01
STEEPEST_DEG = 59.99


def holds(config, nominal, slope: Slope, push_forces_W, p_BQ) -> bool:
    """Whether the belief ``nominal`` standing on ``slope`` has admissible
    forces (``config``'s problem) for its weight with each push force of
    ``push_forces_W`` (k × 3, N) at ``p_BQ`` (m, trunk frame)."""
    on_slope = copy.copy(nominal).on_terrain(slope)
    try:
        q = on_slope.stance_joint_positions()
    except ValueError:
        return False  # the stance is out of the legs' reach
    rows = config.torque_rows(on_slope)
    extra = None
    if rows is not None:
        statics = LegStatics(on_slope)
        context = statics.CreateDefaultContext()
        statics.q_input.FixValue(context, q)
        statics.GetInputPort("theta_hat").FixValue(context, on_slope.theta().ravel())
        if statics.HasInputPort("rpy_WB_est"):
            statics.GetInputPort("rpy_WB_est").FixValue(
                context, rpy_of_rotation(on_slope.R_WB_design()))
        extra = rows.rows(statics.statics_output.Eval(context), np.arange(4))
    for push in np.atleast_2d(push_forces_W):
        problem = initial_wrench_problem(config, on_slope, push, p_BQ)
        if extra is not None:
            problem = ForceDistributionProblem(
                G=problem.G, W=problem.W, extra_rows=extra, **config.problem_fields())
        if not is_resistible(problem):
            return False
    return True


def static_slope_limit(config, nominal, heading_deg, push_forces_W=((0.0, 0.0, 0.0),),
                       p_BQ=(0.0, 0.0, 0.0)) -> float:
    """The steepest slope (degrees, to ``RESOLUTION_DEG``) rising toward
    ``heading_deg`` that the belief's stance holds (``holds``); 0 if not
    even flat ground, ``STEEPEST_DEG`` if every slope."""
    if not holds(config, nominal, Slope(0.0, heading_deg), push_forces_W, p_BQ):
        return 0.0
    low, high = 0.0, STEEPEST_DEG
    if holds(config, nominal, Slope(high, heading_deg), push_forces_W, p_BQ):
        return high
    while high - low > RESOLUTION_DEG:
        middle = 0.5 * (low + high)
        if holds(config, nominal, Slope(middle, heading_deg), push_forces_W, p_BQ):
            low = middle
        else:
            high = middle
    return low


def peak_push_forces(disturbance, duration, samples=400) -> np.ndarray:
    """The push's two extreme forces (2 × 3, N) over ``duration`` (s):
    the samples of ``disturbance.force_W`` farthest along and against the
    direction of its largest one (a sinusoid's two peaks); zeros without
    a push."""
    forces = np.array([disturbance.force_W(t) for t in np.linspace(0.0, duration, samples)])
    largest = forces[np.argmax(np.linalg.norm(forces, axis=1))]
    if not np.any(largest):
        return np.zeros((1, 3))
    along = forces @ largest
    return forces[[int(np.argmax(along)), int(np.argmin(along))]]


# The polyhedra the limit is reported for: the config fields of each.
POLYHEDRA = {"pyramid (4 facets)": {"friction": "pyramid", "friction_facets": 4},
             "8 facets": {"friction": "pyramid", "friction_facets": 8},
             "cone (μ/√2)": {"friction": "cone", "friction_facets": 4}}


def slope_limit_table(scenario, headings_deg) -> list[dict]:
    """``static_slope_limit`` of ``scenario``'s belief and force problem,
    for each heading and polyhedron (``POLYHEDRA``), without the push and
    with its peaks: rows {heading_deg, polyhedron, no_push_deg, push_deg}."""
    import dataclasses

    nominal, push = scenario.belief(), peak_push_forces(scenario.disturbance, scenario.duration)
    p_BQ = scenario.push().p_BQ
    problem = scenario.force_problem()
    rows = []
    for heading in headings_deg:
        for name, fields in POLYHEDRA.items():
            config = dataclasses.replace(problem, **fields)
            rows.append({"heading_deg": float(heading), "polyhedron": name,
                         "no_push_deg": static_slope_limit(config, nominal, heading),
                         "push_deg": static_slope_limit(config, nominal, heading, push, p_BQ)})
    return rows
