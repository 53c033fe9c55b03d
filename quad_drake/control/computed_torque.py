"""Baseline: task-space computed torque per leg from a model of the robot.

With an exact model (``!ComputedTorque {mass_scale: 1.0, kinematic_error:
0.0}``, the oracle) this is what a user with perfect identification would
run; with a wrong one (the default: masses × 1.2, link lengths × (1 + the
scenario's kinematic error)) it is the honest competitor of the adaptive
controller.

Per leg, with the model's J, ẍ_cmd = ẍ_d + K_d (ẋ_d − ẋ) + K_p (x_d − x) and
q̈_cmd = J⁻¹ (ẍ_cmd − J̇ q̇):

    τ = M(q) q̈_cmd + C(q, q̇) q̇ − τ_g(q) − Jᵀ F_d

evaluated by ``CalcInverseDynamics`` of a welded-trunk copy of the model
(the legs as fixed-base arms; the trunk's load enters through F_d).
"""

import typing
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.multibody.tree import JacobianWrtVariable, MultibodyForces
from pydrake.systems.framework import DiagramBuilder, ValueProducer

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.conventions import LEG_NAMES, NUM_JOINTS, NUM_LEGS, PAPER_LINK_LENGTHS
from quad_drake.plant.model import add_quadruped
from quad_drake.control.nominal_model import check_kinematic_error
from quad_drake.wiring import declare_constant_output


@dataclass
class ComputedTorque:
    """The computed-torque baseline (``controller: !ComputedTorque {...}``)
    and the model it believes."""

    # Stiffness K_p (1/s²).
    kp: float = 2500.0
    # Damping K_d (1/s).
    kd: float = 100.0
    # The model's link masses are the true ones × mass_scale.
    mass_scale: float = 1.2
    # Relative error of the model's link lengths, as the scenario's
    # kinematic_error (3 or 12 entries); unset, the scenario's. mass_scale 1
    # and kinematic_error [0, 0, 0] give the oracle.
    kinematic_error: typing.Optional[list[float]] = None

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("kp", "kd", "mass_scale"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name}: must be > 0, got {getattr(self, name)}")
        if self.kinematic_error is not None:
            try:
                check_kinematic_error(self.kinematic_error)
            except ValueError as e:
                raise ValueError(f"kinematic_error: {e}") from e
        return self

    def make_controller(self, nominal, kinematic_error):
        """The baseline with this config's model error (or the scenario's)."""
        error = kinematic_error if self.kinematic_error is None else self.kinematic_error
        return ComputedTorqueController(
            mass_scale=self.mass_scale, length_scale=1.0 + check_kinematic_error(error),
            gains=self)


def scaled_model(mass_scale=1.0, length_scale=1.0):
    """A welded-trunk model of the robot with its link masses × mass_scale
    and its link lengths × length_scale (a number, (3,) per link, or (4, 3)
    per leg and link), and a context holding those parameters:
    (handles, context)."""
    handles = add_quadruped(DiagramBuilder(), weld_trunk=True)
    plant = handles.plant
    context = plant.CreateDefaultContext()
    scales = np.broadcast_to(np.asarray(length_scale, dtype=float), (NUM_LEGS, 3))
    for leg, scale in zip(LEG_NAMES, scales):
        # Link k's CoM, and the frame at its far end (the next joint, or the
        # foot), move with L_k.
        for link, far_end, k in (("hip", f"{leg}_hip_pitch", 0),
                                 ("thigh", f"{leg}_knee", 1), ("shank", None, 2)):
            body = plant.GetBodyByName(f"{leg}_{link}")
            body.SetMass(context, mass_scale * body.default_mass())
            body.SetCenterOfMassInBodyFrame(
                context, scale[k] * body.default_spatial_inertia().get_com())
            frame = (plant.GetJointByName(far_end).frame_on_parent() if far_end
                     else plant.GetFrameByName(f"{leg}_foot"))
            X = frame.GetFixedPoseInBodyFrame()
            frame.SetPoseInParentFrame(context, RigidTransform(
                X.rotation(), scale[k] * X.translation()))
    return handles, context


class ComputedTorqueController(WitnessFreeLeafSystem):
    """The ports of ``FuzzyAdaptiveController``'s core, τ from a model.

    Input ports: q, v, x_foot, xdot_foot, F_des (12 each), x_des (36).
    Output ports: tau (N·m, 12); theta_hat (m, 12), the model's link lengths.
    """

    def __init__(self, mass_scale=1.0, length_scale=1.0,
                 gains: ComputedTorque = ComputedTorque()):
        super().__init__()
        self._handles, model_context = scaled_model(mass_scale, length_scale)
        self._gains = gains.validate()
        plant = self._handles.plant
        self._feet = [plant.GetFrameByName(f"{leg}_foot") for leg in LEG_NAMES]
        self._hips = [plant.GetFrameByName(f"{leg}_hip_frame") for leg in LEG_NAMES]
        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.v_input = self.DeclareVectorInputPort("v", NUM_JOINTS)
        self.x_foot_input = self.DeclareVectorInputPort("x_foot", NUM_JOINTS)
        self.xdot_foot_input = self.DeclareVectorInputPort("xdot_foot", NUM_JOINTS)
        self.F_des_input = self.DeclareVectorInputPort("F_des", NUM_JOINTS)
        self.x_des_input = self.DeclareVectorInputPort("x_des", 3 * NUM_JOINTS)
        self._model_context = self.DeclareCacheEntry(
            "model_context",
            ValueProducer(allocate=Value(model_context).Clone,
                          calc=self._calc_model_context),
            {self.q_input.ticket(), self.v_input.ticket()})
        self.tau_output = self.DeclareVectorOutputPort(
            "tau", NUM_JOINTS, self._calc_tau,
            prerequisites_of_calc={self.all_input_ports_ticket()})
        self.theta_hat_output = declare_constant_output(
            self, "theta_hat", (np.asarray(length_scale, dtype=float)
                                * np.tile(PAPER_LINK_LENGTHS, (NUM_LEGS, 1))).ravel())

    def _calc_model_context(self, context, abstract_value):
        plant = self._handles.plant
        model_context = abstract_value.get_mutable_value()
        plant.SetPositions(model_context, self.q_input.Eval(context))
        plant.SetVelocities(model_context, self.v_input.Eval(context))

    def _calc_tau(self, context, output):
        g = self._gains
        plant = self._handles.plant
        model_context = self._model_context.Eval(context)
        x = self.x_foot_input.Eval(context).reshape(NUM_LEGS, 3)
        xdot = self.xdot_foot_input.Eval(context).reshape(NUM_LEGS, 3)
        F_d = self.F_des_input.Eval(context).reshape(NUM_LEGS, 3)
        x_d, xdot_d, xddot_d = self.x_des_input.Eval(context).reshape(3, NUM_LEGS, 3)
        xddot_cmd = xddot_d + g.kd * (xdot_d - xdot) + g.kp * (x_d - x)
        vdot = np.zeros(NUM_JOINTS)
        load = np.zeros(NUM_JOINTS)
        for leg, (foot, hip) in enumerate(zip(self._feet, self._hips)):
            cols = slice(3 * leg, 3 * leg + 3)
            J = plant.CalcJacobianTranslationalVelocity(
                model_context, JacobianWrtVariable.kV, foot, np.zeros(3), hip, hip)[:, cols]
            Jdot_v = plant.CalcBiasTranslationalAcceleration(
                model_context, JacobianWrtVariable.kV, foot, np.zeros(3), hip, hip).ravel()
            vdot[cols] = np.linalg.solve(J, xddot_cmd[leg] - Jdot_v)
            load[cols] = J.T @ F_d[leg]
        forces = MultibodyForces(plant)
        plant.CalcForceElementsContribution(model_context, forces)
        tau = plant.CalcInverseDynamics(model_context, vdot, forces)
        output.SetFromVector(tau - load)
