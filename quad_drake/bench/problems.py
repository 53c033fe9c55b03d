"""Random force-distribution problems, for the benchmarks and the tests."""

import numpy as np

from quad_drake.forces.distribution import (
    PAPER_F_MAX, PAPER_F_MIN, ForceDistributionProblem, is_resistible)
from quad_drake.statics import grasp_matrix


def random_feasible_problems(count, seed, friction="pyramid"):
    """``count`` resistible problems with irregular 3- and 4-foot layouts
    (feet 0.4–1.0 m fore/aft and 0.3–0.9 m sideways of the reference point,
    0.8–1.1 m below it), random μ in [0.4, 1], wrenches with shear and
    moments, half of them with the paper's bounds; for tests and benchmarks."""
    rng = np.random.default_rng(seed)
    problems = []
    while len(problems) < count:
        k = int(rng.choice([3, 4]))
        signs = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]])[:k]
        p = np.column_stack([signs[:, 0] * rng.uniform(0.4, 1.0, k),
                             signs[:, 1] * rng.uniform(0.3, 0.9, k),
                             rng.uniform(-1.1, -0.8, k)])
        fz = rng.uniform(100.0, 280.0)
        W = np.concatenate([rng.uniform(-0.25, 0.25, 2) * fz, [fz],
                            rng.uniform(-25.0, 25.0, 3)])
        fields = dict(G=grasp_matrix(p), W=W, mu=rng.uniform(0.4, 1.0),
                      friction=friction)
        if rng.integers(2):
            fields.update(f_min=np.tile(PAPER_F_MIN, k), f_max=np.tile(PAPER_F_MAX, k))
        problem = ForceDistributionProblem(**fields)
        if is_resistible(problem):
            problems.append(problem)
    return problems

