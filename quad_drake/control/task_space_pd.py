"""Baseline: task-space PD on the feet + nominal gravity and foot-load
feed-forward, with the adaptive controller's foot sensing and (wrong)
believed link lengths: what a user would otherwise pick for foot tracking
with a force feed-forward."""

from dataclasses import dataclass

import numpy as np

from quad_drake.trunk_attitude import BeliefAttitude
from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.control.kinematics import joint_statics
from quad_drake.control.nominal_model import NominalModel
from quad_drake.robot.similarity import Similarity, scaled
from quad_drake.conventions import NUM_JOINTS, NUM_LEGS
from quad_drake.wiring import declare_constant_output


@dataclass
class TaskSpacePd:
    """The task-space PD baseline (``controller: !TaskSpacePd {...}``), the
    same gains on every foot axis. An unset gain is the paper robot's
    scaled by dynamic similarity (``quad_drake.robot.similarity``).

    With ``kp_stance`` or ``kd_stance`` set, the feet in stance (load
    weight > 0) take those gains and the swing feet ``kp``, ``kd``:
    Cheetah-Software's leg controller under its MPC, whose stance legs apply
    the MPC's forces with little or no position feedback."""

    # The paper robot's values and units (kg, m, s exponents).
    SCALED = {"kp": (20000.0, (1, 0, -2)), "kd": (200.0, (1, 0, -1))}
    # The leg damping gain the rule caps at the control step, with its stiffness.
    DAMPING = {"kd": ("task", ("kp",))}
    DIAGRAM_ARGUMENTS = ("plant_step",)

    # Stiffness (N/m); unset 20000 on the paper robot.
    kp: float | None = None
    # Damping (N·s/m); unset 200.
    kd: float | None = None
    # The stance feet's stiffness (N/m) and damping (N·s/m), as given (not
    # scaled); unset: kp, kd for every foot.
    kp_stance: float | None = None
    kd_stance: float | None = None

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("kp", "kd", "kp_stance", "kd_stance"):
            value = getattr(self, name)
            if value is not None and not 0 <= value < np.inf:
                raise ValueError(f"{name}: must be a finite number >= 0, got {value}")
        return self

    def make_controller(self, nominal: NominalModel, kinematic_error, torque_sensing="contact",
                        plant_step=None):
        return TaskSpacePdController(nominal, nominal.believed_lengths(kinematic_error), self,
                                     plant_step)


class TaskSpacePdController(WitnessFreeLeafSystem):
    """τ = Ĵᵀ (K_p (x_d − x) + K_d (ẋ_d − ẋ)) − τ_g(q; nominal) − Ĵᵀ F_des,
    Ĵ = J(q; θ) with the believed lengths θ, per leg in its hip frame.

    Input ports:
      q (rad): measured joint positions (12).
      x_foot (m), xdot_foot (m/s): measured feet in the hip frames (12).
      F_des (N): desired ground reaction force on each foot (12).
      rpy_WB_est (rad, ``attitude_source`` imu only): the trunk estimate,
        for gravity in the hip frames (``BeliefAttitude``).
      x_des: [x_d; ẋ_d; ẍ_d] (36).
      load (4; with stance gains): the stance load weights, > 0 in stance.
    Output ports:
      tau (N·m): joint torques (12).
      theta_hat (m): the believed link lengths (12); constant.
    """

    def __init__(self, nominal: NominalModel, theta, gains: TaskSpacePd = TaskSpacePd(),
                 plant_step=None):
        super().__init__()
        self._gains = scaled(gains, Similarity.of(nominal.description, plant_step)).validate()
        self._theta = np.asarray(theta, dtype=float).reshape(NUM_LEGS, -1)
        self._weights, self._off_axis = nominal.gravity_weights()
        self._g_H = np.array([0.0, 0.0, -nominal.gravity])
        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.x_foot_input = self.DeclareVectorInputPort("x_foot", NUM_JOINTS)
        self.xdot_foot_input = self.DeclareVectorInputPort("xdot_foot", NUM_JOINTS)
        self.F_des_input = self.DeclareVectorInputPort("F_des", NUM_JOINTS)
        self.x_des_input = self.DeclareVectorInputPort("x_des", 3 * NUM_JOINTS)
        self._attitude = BeliefAttitude(self, nominal)
        g = self._gains
        self._stance_gains = None
        if g.kp_stance is not None or g.kd_stance is not None:
            self._stance_gains = (g.kp if g.kp_stance is None else g.kp_stance,
                                  g.kd if g.kd_stance is None else g.kd_stance)
            self.DeclareVectorInputPort("load", NUM_LEGS)
        self.tau_output = self.DeclareVectorOutputPort(
            "tau", NUM_JOINTS, self._calc_tau,
            prerequisites_of_calc={self.all_input_ports_ticket()})
        self.theta_hat_output = declare_constant_output(
            self, "theta_hat", self._theta.ravel())

    def _calc_tau(self, context, output):
        g = self._gains
        q = self.q_input.Eval(context).reshape(NUM_LEGS, 3)
        x_d, xdot_d, _ = self.x_des_input.Eval(context).reshape(3, NUM_LEGS, 3)
        kp, kd = g.kp, g.kd
        if self._stance_gains is not None:
            stance = (self.GetInputPort("load").Eval(context) > 0.0)[:, None]
            kp = np.where(stance, self._stance_gains[0], g.kp)
            kd = np.where(stance, self._stance_gains[1], g.kd)
        foot_force = (kp * (x_d - self.x_foot_input.Eval(context).reshape(NUM_LEGS, 3))
                      + kd * (xdot_d - self.xdot_foot_input.Eval(context).reshape(NUM_LEGS, 3))
                      - self.F_des_input.Eval(context).reshape(NUM_LEGS, 3))
        output.SetFromVector(joint_statics(
            q, self._theta, self._weights,
            self._attitude.gravity_B(context, self._g_H), foot_force,
            off_axis=self._off_axis).ravel())
