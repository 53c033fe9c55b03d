"""Foot positions and velocities as the belief senses them (``foot_sensing``).

The controllers, the force optimizer, the push observer and the crawl's
touchdown search all read ``x_foot`` (m) and ``xdot_foot`` (m/s): each
foot's centre p_HF in its hip frame H and its velocity relative to the
trunk. Where those come from is an assumption, and a scenario's choice:

* ``exact`` — the paper's premise for its adaptive Jacobian: x is measured
  in task space by a sensor independent of the kinematic model (the
  station's ``x_foot_sensor``: the true feet, with the encoders' noise).
* ``encoders`` — what a legged robot without external sensing does: x̂ =
  A(q) θ_b and ẋ̂ = J(q; θ_b) q̇ from the (noisy) encoders through the
  fixed believed lengths θ_b it is calibrated with (the nominal lengths
  with the scenario's ``kinematic_error``), not the adapting θ̂. A wrong
  length then shows up in x̂ itself, centimetres at the stance.
* ``adapted`` — not in the paper: the same kinematics through the
  controller's current estimate θ̂ (its ``theta_hat`` output, a state
  output, so no algebraic loop).
"""

import numba
import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import PassThrough

from quad_drake.conventions import LEG_SIDES, LENGTH_COLUMNS, NUM_JOINTS, NUM_LEGS
from quad_drake.framework import SplitVector, WitnessFreeLeafSystem
from quad_drake.leg_chain import leg_kinematics

FOOT_SENSING = ("exact", "encoders", "adapted")
# The estimator's outputs, in the order of its vector.
FEET = (("x_foot", NUM_JOINTS), ("xdot_foot", NUM_JOINTS))


@numba.njit(cache=True)
def encoder_feet(q, v, theta, sides):
    """[x̂; ẋ̂] (24): each foot p_HF = A(q) θ (m) and J(q; θ) q̇ (m/s),
    leg-major, for link lengths ``theta`` (12, leg-major (w, L2, L3), or
    24 of a widened leg's (w, p1z, p2x, L2, p3x, L3)) and the legs' sides
    (+1 left); compiled."""
    width = theta.size // 4
    offsets = np.zeros((4, 4, 3))
    for leg in range(4):
        t = theta[width * leg:width * (leg + 1)]
        offsets[leg, 1, 1] = sides[leg] * t[0]
        if width == 3:
            offsets[leg, 2, 2] = -t[1]
            offsets[leg, 3, 2] = -t[2]
        else:
            offsets[leg, 1, 2] = t[1]
            offsets[leg, 2, 0] = t[2]
            offsets[leg, 2, 2] = -t[3]
            offsets[leg, 3, 0] = t[4]
            offsets[leg, 3, 2] = -t[5]
    x, J = leg_kinematics(q, offsets)
    out = np.empty(24)
    for leg in range(4):
        for i in range(3):
            out[3 * leg + i] = x[leg, i]
            rate = 0.0
            for j in range(3):
                rate += J[leg, i, j] * v[3 * leg + j]
            out[12 + 3 * leg + i] = rate
    return out


class EncoderFeet(WitnessFreeLeafSystem):
    """[x̂; ẋ̂] from the encoders through link lengths.

    Input ports:
      q (rad), v (rad/s): measured joint positions and velocities (12).
      theta_hat (m, 12; only if ``adapted``): the lengths to use, e.g. the
        adaptive controller's estimate.
    Output port:
      feet: [x̂ (m, 12); ẋ̂ (m/s, 12)], leg-major, in the hip frames.
    """

    def __init__(self, theta_belief, adapted=False):
        super().__init__()
        self._theta = np.asarray(theta_belief, dtype=float).ravel().copy()
        width = self._theta.size // NUM_LEGS
        if (self._theta.size not in (3 * NUM_LEGS, 6 * NUM_LEGS) or not np.all(
                self._theta.reshape(NUM_LEGS, width)[:, list(LENGTH_COLUMNS[width])] > 0)):
            raise ValueError("theta_belief: 12 link lengths > 0 (or a widened leg's 24, "
                             "its L2, L3 > 0), leg-major")
        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.v_input = self.DeclareVectorInputPort("v", NUM_JOINTS)
        self.theta_input = (self.DeclareVectorInputPort("theta_hat", self._theta.size)
                            if adapted else None)
        self.feet_output = self.DeclareVectorOutputPort(
            "feet", 2 * NUM_JOINTS, self._calc_feet,
            prerequisites_of_calc={self.all_input_ports_ticket()})

    def _calc_feet(self, context, output):
        theta = self._theta if self.theta_input is None else self.theta_input.Eval(context)
        output.SetFromVector(encoder_feet(self.q_input.Eval(context),
                                          self.v_input.Eval(context), theta, LEG_SIDES))


class SensedFeet(Diagram):
    """``foot_sensing: exact``: the independent foot sensor's readings
    passed on as they are (Drake ``PassThrough``s, no Python call).

    Input ports: x_foot_sensor (m), xdot_foot_sensor (m/s) (12 each).
    Output ports: x_foot, xdot_foot.
    """

    def __init__(self):
        super().__init__()
        builder = DiagramBuilder()
        for name, size in FEET:
            through = builder.AddNamedSystem(name, PassThrough(size))
            builder.ExportInput(through.get_input_port(), f"{name}_sensor")
            builder.ExportOutput(through.get_output_port(), name)
        builder.BuildInto(self)


def make_foot_estimator(foot_sensing: str, theta_belief):
    """The system of a ``foot_sensing`` choice, with outputs x_foot and
    xdot_foot; ``theta_belief`` (4, 3) (m) the calibrated lengths of
    ``encoders``."""
    if foot_sensing not in FOOT_SENSING:
        raise ValueError(f"foot_sensing: expected one of {', '.join(FOOT_SENSING)}, "
                         f"got {foot_sensing!r}")
    if foot_sensing == "exact":
        return SensedFeet()
    return SplitVector(EncoderFeet(theta_belief, adapted=foot_sensing == "adapted"), FEET)
