"""What every desired motion outputs, and the LeafSystem that outputs it."""

from dataclasses import dataclass, field

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import ValueProducer

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.conventions import NUM_JOINTS, NUM_LEGS

# The output ports of every motion, which a diagram hands on by name.
MOTION_PORTS = ("x_des", "contact_planned", "load_planned", "a_WB_des", "p_WB_des",
                "v_WB_des", "yaw_WB_des", "w_legs_des")


def motion_signals(motion) -> dict:
    """{name: OutputPort} of every output of a motion system:
    ``MOTION_PORTS`` and a motion's own (a gait's ``gait``, ``footholds``)."""
    return {motion.get_output_port(i).get_name(): motion.get_output_port(i)
            for i in range(motion.num_output_ports())}


@dataclass
class MotionSample:
    """The desired motion at one time (belief; hip frames, leg-major)."""

    # Foot centres x_d (m), their rates ẋ_d (m/s) and ẍ_d (m/s²) in the hip
    # frames (12 each).
    x: np.ndarray
    xdot: np.ndarray
    xddot: np.ndarray
    # 1 for a foot planned on the ground (4).
    contact: np.ndarray
    # Each foot's planned share of the load, 1 in stance, 0 in swing,
    # ramping in between (4).
    load: np.ndarray
    # The trunk's planned acceleration in the world (m/s², 3).
    a_WB: np.ndarray
    # The trunk's planned position in the plan frame, the world frame with
    # the trunk's start below its origin (m, 3).
    p_WB: np.ndarray
    # Its velocity (m/s, 3).
    v_WB: np.ndarray
    # Its planned yaw (rad) and yaw rate (rad/s) (2); zero but for a turn.
    yaw_WB: np.ndarray = field(default_factory=lambda: np.zeros(2))
    # The rate of the legs' planned momentum beyond the trunk's
    # acceleration, [force (N); moment about the CoM (N·m)] in the world
    # (6); zero but for the crawl.
    w_legs: np.ndarray = field(default_factory=lambda: np.zeros(6))


class MotionSource(WitnessFreeLeafSystem):
    """A desired motion's ports, from ``evaluate(t) -> MotionSample``.

    Output ports:
      x_des: [x_d (m, 12); ẋ_d (m/s, 12); ẍ_d (m/s², 12)], leg-major.
      contact_planned (4): 1 for a foot planned on the ground.
      load_planned (4): each foot's planned load weight in [0, 1].
      a_WB_des (m/s², 3): the trunk's planned acceleration.
      p_WB_des (m, 3): the trunk's planned position.
      v_WB_des (m/s, 3): the trunk's planned velocity.
      yaw_WB_des (2): the trunk's planned yaw (rad) and yaw rate (rad/s).
      w_legs_des (6): the rate of the legs' planned momentum beyond the
        trunk's acceleration, [force (N); moment about the CoM (N·m)].

    A motion that does not change with time (``time_varying`` false) is
    evaluated once, not at every step. A motion with feedback declares its
    inputs and state in ``_declare_feedback`` (returning the tickets x_des
    then depends on) and adds to the plan in ``_x_des``.
    """

    def __init__(self, time_varying: bool):
        super().__init__()
        feedback = self._declare_feedback()
        ticket = self.time_ticket() if time_varying else self.nothing_ticket()
        self._sample = self.DeclareCacheEntry(
            "sample", ValueProducer(allocate=Value(self.evaluate(0.0)).Clone,
                                    calc=self._calc_sample), {ticket})
        prerequisites = {self._sample.ticket()}
        self.x_des_output = self.DeclareVectorOutputPort(
            "x_des", 3 * NUM_JOINTS, lambda context, output: output.SetFromVector(
                np.concatenate(self._x_des(context))),
            prerequisites_of_calc=prerequisites | feedback)
        for name, size, field in (("contact_planned", NUM_LEGS, "contact"),
                                  ("load_planned", NUM_LEGS, "load"),
                                  ("a_WB_des", 3, "a_WB"),
                                  ("p_WB_des", 3, "p_WB"),
                                  ("v_WB_des", 3, "v_WB"),
                                  ("yaw_WB_des", 2, "yaw_WB"),
                                  ("w_legs_des", 6, "w_legs")):
            self.DeclareVectorOutputPort(
                name, size, lambda context, output, field=field: output.SetFromVector(
                    getattr(self._sample.Eval(context), field)),
                prerequisites_of_calc=prerequisites)

    def _declare_feedback(self) -> set:
        return set()

    def sample(self, context) -> MotionSample:
        """The (cached) planned sample at the context's time."""
        return self._sample.Eval(context)

    def _x_des(self, context):
        sample = self._sample.Eval(context)
        return sample.x, sample.xdot, sample.xddot

    def _calc_sample(self, context, abstract_value):
        abstract_value.set_value(self.evaluate(context.get_time()))

    def evaluate(self, t) -> MotionSample:
        raise NotImplementedError
