"""Each foot's contact flag from its measured force, as a robot detects it.

A foot is flagged down when its measured normal force rises above
``on_N`` and flagged up again only when it falls below ``off_N``: the
hysteresis keeps noise and the short bounces of a touchdown from toggling
the flag. With the force sensors' noise σ (``sensor_noise.force_std``; 1 N
in the realistic scenarios) the defaults sit at 10 σ and 4 σ: an unloaded
foot crosses 10 N by noise with probability ≈ 1e-23 per sample, and a loaded
foot (tens of newtons) does not fall below 4 N by noise. A touching foot
carrying less than ``off_N`` reads as up: such a foot holds nothing of the
weight. The flag is held from the previous plant step's force (one step of
lag, 1–1.5 ms), so the estimator costs one update per plant step.

The plant's own contact results (``contact_true``) are the truth, for the
metrics only.
"""

from dataclasses import dataclass

import numba
import numpy as np
from pydrake.systems.framework import BasicVector

from quad_drake.conventions import NUM_JOINTS, NUM_LEGS
from quad_drake.framework import WitnessFreeLeafSystem


@dataclass
class ContactDetection:
    """The measured-force thresholds of the contact flags (module docstring)."""

    # A foot up is flagged down when its normal force exceeds this (N).
    on_N: float = 10.0
    # A foot down is flagged up when its normal force falls below this (N).
    off_N: float = 4.0

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        if not 0 <= self.off_N < np.inf:
            raise ValueError(f"off_N: must be a finite number >= 0, got {self.off_N}")
        if not self.off_N <= self.on_N < np.inf:
            raise ValueError(f"on_N: must be finite and >= off_N ({self.off_N}), "
                             f"got {self.on_N}")
        return self


@numba.njit(cache=True)
def next_contact(flags, F_meas, on_N, off_N):
    """The flags (4) after one sample of the measured forces (12, [f_o,
    f_t, f_n] per foot; f_n is world z on flat ground); compiled."""
    out = np.empty(4)
    for foot in range(4):
        f_n = F_meas[3 * foot + 2]
        out[foot] = 1.0 if f_n > on_N or (flags[foot] > 0.5 and f_n >= off_N) else 0.0
    return out


def next_contact_reference(flags, F_meas, on_N, off_N):
    """The numpy statement of ``next_contact``."""
    f_n = np.asarray(F_meas, dtype=float)[2::3]
    return ((f_n > on_N) | ((np.asarray(flags) > 0.5) & (f_n >= off_N))).astype(float)


class ContactEstimator(WitnessFreeLeafSystem):
    """Contact flags from the measured foot forces, with hysteresis.

    Input port: F_meas (N, 12): the measured ground force on each foot.
    Output port: contact (4): 1.0 for a foot flagged down, from the
      discrete state (all down at the start: the robot starts standing).
    Updated every ``period`` s (the plant step).
    """

    def __init__(self, period, config: ContactDetection = ContactDetection()):
        super().__init__()
        self._config = config.validate()
        self.F_meas_input = self.DeclareVectorInputPort("F_meas", NUM_JOINTS)
        self._state = self.DeclareDiscreteState(BasicVector(np.ones(NUM_LEGS)))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.contact_output = self.DeclareStateOutputPort("contact", self._state)

    def _update(self, context, discrete_state):
        c = self._config
        discrete_state.get_mutable_vector(self._state).SetFromVector(next_contact(
            context.get_discrete_state(self._state).value(),
            self.F_meas_input.Eval(context), c.on_N, c.off_N))
