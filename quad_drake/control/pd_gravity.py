"""Baseline: joint PD along the desired feet + nominal gravity and foot-load feed-forward."""

from dataclasses import dataclass

import numpy as np

from quad_drake.trunk_attitude import BeliefAttitude
from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.control.kinematics import foot_jacobian, inverse_kinematics, joint_statics
from quad_drake.conventions import NUM_JOINTS, NUM_LEGS
from quad_drake.control.nominal_model import NominalModel
from quad_drake.robot.similarity import Similarity, scaled
from quad_drake.wiring import declare_constant_output


@dataclass
class PdGravity:
    """The joint PD + gravity baseline (``controller: !PdGravity {...}``);
    the same gains for all 12 joints. An unset gain is the paper robot's
    scaled by dynamic similarity (``quad_drake.robot.similarity``)."""

    # The paper robot's values and units (kg, m, s exponents).
    SCALED = {"kp": (3000.0, (1, 2, -2)), "kd": (100.0, (1, 2, -1))}
    # The leg damping gain the rule caps at the control step, with its stiffness.
    DAMPING = {"kd": ("joint", ("kp",))}
    DIAGRAM_ARGUMENTS = ("plant_step",)

    # Proportional gain (N·m/rad); unset 3000 on the paper robot.
    kp: float | None = None
    # Derivative gain (N·m·s/rad); unset 100.
    kd: float | None = None

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("kp", "kd"):
            if getattr(self, name) is not None and not getattr(self, name) >= 0:
                raise ValueError(f"{name}: must be >= 0, got {getattr(self, name)}")
        return self

    def make_controller(self, nominal: NominalModel, kinematic_error, torque_sensing="contact",
                        plant_step=None):
        """Joint PD with the believed (wrong) lengths; unset gains scaled to
        the robot, capped at the control step ``plant_step`` (s)."""
        return JointPdGravityController(nominal, nominal.believed_lengths(kinematic_error), self,
                                        plant_step)


class JointPdGravityController(WitnessFreeLeafSystem):
    """τ = Kp (q_d − q) + Kd (q̇_d − q̇) − τ_g(q; nominal) − Ĵ(q; θ)ᵀ F_des.

    The joint targets follow the desired feet through the belief's inverse
    kinematics, q_d = IK(x_d; θ) and q̇_d = Ĵ(q_d; θ)⁻¹ ẋ_d with the believed
    lengths θ, so that the baseline attempts the motion it is scored on (in
    the stance, the believed stance posture). The feed-forward holds the
    legs' own weight (``leg_gravity_torque``) and makes each foot push so
    that the ground returns F_des on it, both from the ``NominalModel``;
    nothing is read from the plant. Gravity reaches the hip frames by the
    belief's trunk attitude (``quad_drake.trunk_attitude``).

    Input ports:
      q (rad), v (rad/s): measured joint positions and velocities (12).
      F_des (N): desired ground reaction force on each foot, leg-major
        [f_o, f_t, f_n] (12).
      rpy_WB_est (rad, ``attitude_source`` imu only): the trunk estimate,
        for gravity in the hip frames (``BeliefAttitude``).
      x_des: [x_d; ẋ_d; ẍ_d] (36), the desired feet in the hip frames.
    Output ports:
      tau (N·m): joint torques in actuator order (12).
      theta_hat (m): the link lengths it believes, leg-major (12); constant.
    """

    def __init__(self, nominal: NominalModel, theta, gains: PdGravity = PdGravity(),
                 plant_step=None):
        super().__init__()
        gains = scaled(gains, Similarity.of(nominal.description, plant_step)).validate()
        self._gains = gains
        self._theta = np.asarray(theta, dtype=float).reshape(NUM_LEGS, -1)
        self._weights, self._off_axis = nominal.gravity_weights()
        self._g_H = np.array([0.0, 0.0, -nominal.gravity])
        self._knees = nominal.knee_directions
        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.v_input = self.DeclareVectorInputPort("v", NUM_JOINTS)
        self.F_des_input = self.DeclareVectorInputPort("F_des", NUM_JOINTS)
        self.x_des_input = self.DeclareVectorInputPort("x_des", 3 * NUM_JOINTS)
        self._attitude = BeliefAttitude(self, nominal)
        self.tau_output = self.DeclareVectorOutputPort(
            "tau", NUM_JOINTS, self._calc_tau,
            prerequisites_of_calc={self.all_input_ports_ticket()})
        self.theta_hat_output = declare_constant_output(
            self, "theta_hat", self._theta.ravel())

    def joint_targets(self, x_des):
        """(q_d, q̇_d) (12 each) of the desired feet [x_d; ẋ_d; ẍ_d] (36)."""
        x_d, xdot_d, _ = np.asarray(x_des, dtype=float).reshape(3, NUM_LEGS, 3)
        q_d = inverse_kinematics(x_d, self._theta, knees=self._knees)
        qdot_d = np.linalg.solve(foot_jacobian(q_d, self._theta), xdot_d[:, :, None])
        return q_d.ravel(), qdot_d.ravel()

    def _calc_tau(self, context, output):
        q = self.q_input.Eval(context)
        v = self.v_input.Eval(context)
        q_d, qdot_d = self.joint_targets(self.x_des_input.Eval(context))
        feed_forward = joint_statics(
            q.reshape(NUM_LEGS, 3), self._theta, self._weights,
            self._attitude.gravity_B(context, self._g_H),
            -self.F_des_input.Eval(context).reshape(NUM_LEGS, 3), off_axis=self._off_axis)
        output.SetFromVector(
            self._gains.kp * (q_d - q) + self._gains.kd * (qdot_d - v)
            + feed_forward.ravel())
