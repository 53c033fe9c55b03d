"""Baseline: joint PD around the stance + nominal gravity and foot-load feed-forward."""

from dataclasses import dataclass

import numpy as np

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.control.kinematics import joint_statics
from quad_drake.conventions import NUM_JOINTS, NUM_LEGS, stance_joint_positions
from quad_drake.control.nominal_model import NominalModel
from quad_drake.wiring import declare_constant_output


@dataclass
class PdGravity:
    """The joint PD + gravity baseline (``controller: !PdGravity {...}``);
    the same gains for all 12 joints."""

    # Proportional gain (N·m/rad).
    kp: float = 3000.0
    # Derivative gain (N·m·s/rad).
    kd: float = 100.0

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("kp", "kd"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name}: must be >= 0, got {getattr(self, name)}")
        return self

    def make_controller(self, nominal: NominalModel, kinematic_error):
        """PD about the believed stance, with the believed (wrong) lengths."""
        theta = nominal.believed_lengths(kinematic_error)
        return JointPdGravityController(
            nominal, stance_joint_positions(theta, nominal.foot_radius), self, theta)


class JointPdGravityController(WitnessFreeLeafSystem):
    """τ = Kp (q_ref − q) − Kd q̇ − τ_g(q; nominal) − Ĵ(q; θ_nom)ᵀ F_des.

    The feed-forward holds the legs' own weight (``leg_gravity_torque``) and
    makes each foot push so that the ground returns F_des on it, both from the
    ``NominalModel`` the scenario gives; nothing is read from the plant. The
    hip frames are taken as level (no trunk orientation is measured).

    Input ports:
      q (rad), v (rad/s): measured joint positions and velocities (12).
      F_des (N): desired ground reaction force on each foot, leg-major
        [f_o, f_t, f_n] (12).
    Output ports:
      tau (N·m): joint torques in actuator order (12).
      theta_hat (m): the link lengths it believes, leg-major (12); constant.
    """

    def __init__(self, nominal: NominalModel, q_ref, gains: PdGravity = PdGravity(),
                 theta=None):
        super().__init__()
        q_ref = np.asarray(q_ref, dtype=float)
        if q_ref.shape != (NUM_JOINTS,):
            raise ValueError(f"q_ref must have {NUM_JOINTS} entries")
        gains.validate()
        self._q_ref = q_ref
        self._gains = gains
        # The believed link lengths (4, 3), the nominal ones by default.
        self._theta = nominal.theta() if theta is None else np.asarray(theta, float)
        self._link_masses = np.asarray(nominal.link_masses, dtype=float)
        self._g_H = np.array([0.0, 0.0, -nominal.gravity])
        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.v_input = self.DeclareVectorInputPort("v", NUM_JOINTS)
        self.F_des_input = self.DeclareVectorInputPort("F_des", NUM_JOINTS)
        self.tau_output = self.DeclareVectorOutputPort(
            "tau", NUM_JOINTS, self._calc_tau,
            prerequisites_of_calc={self.all_input_ports_ticket()})
        self.theta_hat_output = declare_constant_output(
            self, "theta_hat", self._theta.ravel())

    def _calc_tau(self, context, output):
        q = self.q_input.Eval(context)
        v = self.v_input.Eval(context)
        feed_forward = joint_statics(
            q.reshape(NUM_LEGS, 3), self._theta, self._link_masses, self._g_H,
            -self.F_des_input.Eval(context).reshape(NUM_LEGS, 3))
        output.SetFromVector(
            self._gains.kp * (self._q_ref - q) - self._gains.kd * v
            + feed_forward.ravel())
