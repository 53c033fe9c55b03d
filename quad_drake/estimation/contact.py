"""Each foot's contact flag from its measured force, as a robot detects it.

A foot is flagged down when its measured normal force rises above ``on``
and flagged up again only when it falls below ``off``: the hysteresis
keeps noise and the short bounces of a touchdown from toggling the flag.
The thresholds are set against the force sensors' noise σ
(``sensor_noise.force_std``), as a detector is tuned to its sensor: by
default on = max(1 N, 6 σ) and off = max(0.5 N, 3 σ). With the realistic
σ = 1 N that is 6 N and 3 N: an unloaded foot reads above 6 σ by noise with
probability 1e-9 per sample, and a foot carrying 10 N or more reads below
3 N (7 σ under) as rarely. Without noise the floors only separate a
touching foot from one in the air; higher thresholds would declare a
lightly loaded stance foot up, and the force optimizer would then unload
it further (measured: the crawl under the paper's push, 10 N / 4 N, loses
its support at 14 s; with these, it keeps it). A touching foot carrying
less than ``off`` reads as up: it holds nothing of the weight. The flag
is held from the previous plant step's force (one step of lag, 1–1.5 ms),
so the estimator costs one update per plant step.

The plant's own contact results (``contact_true``) are the truth, for the
metrics only.
"""

import typing
from dataclasses import dataclass

import numba
import numpy as np
from pydrake.systems.framework import BasicVector

from quad_drake.conventions import NUM_JOINTS, NUM_LEGS
from quad_drake.framework import WitnessFreeLeafSystem

# The default thresholds: multiples of the force noise σ, with floors (N).
ON_SIGMAS, ON_FLOOR_N = 6.0, 1.0
OFF_SIGMAS, OFF_FLOOR_N = 3.0, 0.5


@dataclass
class ContactDetection:
    """The measured-force thresholds of the contact flags (module docstring)."""

    # A foot up is flagged down when its normal force exceeds this (N);
    # unset, max(1 N, 6 σ) for the force noise σ.
    on_N: typing.Optional[float] = None
    # A foot down is flagged up when its normal force falls below this (N);
    # unset, max(0.5 N, 3 σ).
    off_N: typing.Optional[float] = None

    def thresholds(self, force_std=0.0) -> tuple[float, float]:
        """(on, off) (N) for force noise ``force_std`` (N)."""
        on = max(ON_FLOOR_N, ON_SIGMAS * force_std) if self.on_N is None else self.on_N
        off = max(OFF_FLOOR_N, OFF_SIGMAS * force_std) if self.off_N is None else self.off_N
        return on, off

    def validate(self, force_std=0.0):
        """Raises ValueError naming the first unusable field."""
        on, off = self.thresholds(force_std)
        if not 0 <= off < np.inf:
            raise ValueError(f"off_N: must be a finite number >= 0, got {off}")
        if not off <= on < np.inf:
            raise ValueError(f"on_N: must be finite and >= off_N ({off}), got {on}")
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
    Updated every ``period`` s (the plant step), with the thresholds of
    ``config`` for the force noise ``force_std`` (N).
    """

    def __init__(self, period, config: ContactDetection = ContactDetection(), force_std=0.0):
        super().__init__()
        self._on, self._off = config.validate(force_std).thresholds(force_std)
        self.F_meas_input = self.DeclareVectorInputPort("F_meas", NUM_JOINTS)
        self._state = self.DeclareDiscreteState(BasicVector(np.ones(NUM_LEGS)))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.contact_output = self.DeclareStateOutputPort("contact", self._state)

    def _update(self, context, discrete_state):
        discrete_state.get_mutable_vector(self._state).SetFromVector(next_contact(
            context.get_discrete_state(self._state).value(),
            self.F_meas_input.Eval(context), self._on, self._off))
