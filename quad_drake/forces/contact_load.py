"""Each foot's load weight for the force optimizer: the planned schedule
combined with the measured contact."""

import numba
import numpy as np
from pydrake.systems.framework import BasicVector

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.conventions import NUM_LEGS


class ContactLoad(WitnessFreeLeafSystem):
    """ℓ_i = min(planned load_i, contact ramp_i), sampled every ``period``.

    The planned load (the motion's ``load_planned``) ramps a foot down
    before its planned lift-off and up after its planned touchdown. The
    contact ramp r_i follows the measured contact at a bounded rate: it
    rises to 1 in ``ramp_time`` s while the foot is on the ground and falls
    to 0 as fast while it is off; it is 0 through a planned swing. So after
    a late touchdown the load ramps up from the moment the foot lands, a
    foot down early waits for its plan, a foot that chatters on the ground
    for a few plant steps at touchdown keeps a steady load, and a stance
    foot that loses contact is unloaded within ``ramp_time``: no step in
    F_d either way.

    With ``ramp_time`` None the measured contact is not read: ℓ is the
    planned load (the convex MPC's choice, as Cheetah-Software's: a foot
    planned down is pushed down, and finds the ground, however late).

    Input ports:
      contact (4): 1 for a foot measured on the ground.
      load_planned (4): the planned load weights in [0, 1].
    Output port:
      load (4): ℓ, held between samples (the force optimizer's stance).
    Discrete state: [r (4); ℓ (4)], 1 at the start (the robot stands).
    """

    def __init__(self, period, ramp_time):
        super().__init__()
        if not (period > 0 and (ramp_time is None or ramp_time > 0)):
            raise ValueError("period and ramp_time must be > 0")
        self._increment = None if ramp_time is None else period / ramp_time
        self.contact_input = self.DeclareVectorInputPort("contact", NUM_LEGS)
        self.load_planned_input = self.DeclareVectorInputPort("load_planned", NUM_LEGS)
        self._state = self.DeclareDiscreteState(BasicVector(np.ones(2 * NUM_LEGS)))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.load_output = self.DeclareVectorOutputPort(
            "load", NUM_LEGS, lambda context, output: output.SetFromVector(
                context.get_discrete_state(self._state).value()[NUM_LEGS:]),
            prerequisites_of_calc={self.discrete_state_ticket(self._state)})

    def _update(self, context, discrete_state):
        if self._increment is None:
            planned = np.clip(self.load_planned_input.Eval(context), 0.0, 1.0)
            discrete_state.get_mutable_vector(self._state).SetFromVector(
                np.concatenate([planned, planned]))
            return
        discrete_state.get_mutable_vector(self._state).SetFromVector(next_loads(
            context.get_discrete_state(self._state).value(),
            self.contact_input.Eval(context), self.load_planned_input.Eval(context),
            self._increment))


def next_loads_reference(state, contact, planned, increment):
    """The numpy statement of ``next_loads``."""
    ramp = state[:NUM_LEGS]
    planned = np.clip(planned, 0.0, 1.0)
    ramp = np.where(planned == 0.0, 0.0, np.clip(
        ramp + np.where(contact > 0.5, increment, -increment), 0.0, 1.0))
    return np.concatenate([ramp, np.minimum(planned, ramp)])


@numba.njit(cache=True)
def next_loads(state, contact, planned, increment):
    """[r; ℓ] after one sample from [r; ℓ] (8), the measured contact (4)
    and the planned loads (4): r moves by ±``increment`` within [0, 1] (0
    through a planned swing), ℓ = min(planned, r); compiled."""
    out = np.empty(2 * NUM_LEGS)
    for foot in range(NUM_LEGS):
        plan = min(max(planned[foot], 0.0), 1.0)
        ramp = state[foot] + (increment if contact[foot] > 0.5 else -increment)
        ramp = 0.0 if plan == 0.0 else min(max(ramp, 0.0), 1.0)
        out[foot] = ramp
        out[NUM_LEGS + foot] = min(plan, ramp)
    return out
