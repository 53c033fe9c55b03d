"""Baseline: task-space computed torque per leg from the believed model.

Per leg, with the model's J, ẍ_cmd = ẍ_d + K_d (ẋ_d − ẋ) + K_p (x_d − x) and
q̈_cmd = J⁻¹ (ẍ_cmd − J̇ q̇):

    τ = M(q) q̈_cmd + C(q, q̇) q̇ − τ_g(q) − Jᵀ F_d

evaluated by ``CalcInverseDynamics`` of a model built from the belief alone
(``believed_legs``: the ``NominalModel``'s masses, inertias and midpoint
CoMs, the believed link lengths with the scenario's ``kinematic_error``;
the legs as fixed-base arms, the trunk's load entering through F_d). It
never parses the robot's description or reads the plant: with a wrong
belief it is the honest competitor of the adaptive controller; the oracle
(``quad-drake compare``'s ``computed_torque_true``) is the same controller
run with a belief equal to the truth.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (
    FixedOffsetFrame, JacobianWrtVariable, MultibodyForces, RevoluteJoint,
    RotationalInertia, SpatialInertia)
from pydrake.systems.framework import ValueProducer

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.trunk_attitude import BeliefAttitude
from quad_drake.conventions import LEG_NAMES, LEG_SIDES, LINK_COLUMNS, NUM_JOINTS, NUM_LEGS
from quad_drake.control.kinematics import leg_gravity_torque, link_vectors
from quad_drake.control.nominal_model import NominalModel
from quad_drake.robot.similarity import Similarity, scaled
from quad_drake.wiring import declare_constant_output


@dataclass
class ComputedTorque:
    """The computed-torque baseline (``controller: !ComputedTorque {...}``);
    its model is the scenario's belief. An unset gain is the paper robot's
    scaled by dynamic similarity (``quad_drake.robot.similarity``)."""

    # The paper robot's values and units (kg, m, s exponents).
    SCALED = {"kp": (2500.0, (0, 0, -2)), "kd": (100.0, (0, 0, -1))}

    # Stiffness K_p (1/s²); unset 2500 on the paper robot.
    kp: float | None = None
    # Damping K_d (1/s); unset 100.
    kd: float | None = None

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("kp", "kd"):
            if getattr(self, name) is not None and not getattr(self, name) > 0:
                raise ValueError(f"{name}: must be > 0, got {getattr(self, name)}")
        return self

    def make_controller(self, nominal, kinematic_error, torque_sensing="contact"):
        """The baseline with the scenario's belief."""
        return ComputedTorqueController(nominal, nominal.believed_lengths(kinematic_error),
                                        gains=self)


def believed_legs(nominal: NominalModel, theta):
    """The four legs as fixed-base arms from the belief: a finalized
    continuous ``MultibodyPlant`` whose hip frames ``<leg>_hip_frame`` sit at
    the hips (trunk-aligned, the trunk welded to the world), joints
    ``<leg>_hip_abad`` (x), ``_hip_pitch`` and ``_knee`` (y), leg-major in
    q, link k the vector θ stands for (``theta`` (4, K), m;
    ``kinematics.link_vectors``) with the nominal mass,
    inertia and its believed CoM (``NominalModel.com_scales``:
    along the link at its fraction of the length θ_k, plus its off-axis
    part), and a ``<leg>_foot`` frame at the shank's end; gravity
    −``nominal.gravity`` along z."""
    theta = np.asarray(theta, dtype=float).reshape(NUM_LEGS, -1)
    vectors = link_vectors(theta, LEG_SIDES)
    # Each link's fraction sits in the scales' columns of its own link.
    first = LINK_COLUMNS[theta.shape[1]]
    inertias = nominal.leg_inertias()
    masses = nominal.leg_masses()
    scales, off_axis = nominal.com_scales()
    p_BH = nominal.p_BH()
    plant = MultibodyPlant(0.0)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -nominal.gravity])
    for leg, (name, side) in enumerate(zip(LEG_NAMES, LEG_SIDES)):
        # Each joint's offset to the next (m) and its axis.
        ends = vectors[leg]
        parent = plant.AddFrame(FixedOffsetFrame(
            f"{name}_hip_frame", plant.world_frame(), RigidTransform(p_BH[leg])))
        for k, (link, joint, axis) in enumerate(zip(
                ("hip", "thigh", "shank"), ("hip_abad", "hip_pitch", "knee"),
                ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]))):
            body = plant.AddRigidBody(f"{name}_{link}", SpatialInertia.MakeFromCentralInertia(
                masses[leg, k], scales[leg, k, first[k]] * ends[k] + off_axis[leg, k],
                RotationalInertia(*inertias[leg, k])))
            plant.AddJoint(RevoluteJoint(f"{name}_{joint}", parent, body.body_frame(), axis))
            parent = plant.AddFrame(FixedOffsetFrame(
                f"{name}_{'foot' if k == 2 else link + '_end'}", body.body_frame(),
                RigidTransform(ends[k])))
    plant.Finalize()
    return plant


class ComputedTorqueController(WitnessFreeLeafSystem):
    """The ports of ``FuzzyAdaptiveController``'s core, τ from a model.

    Input ports: q, v, x_foot, xdot_foot, F_des (12 each), x_des (36);
    rpy_WB_est (3) with ``attitude_source`` imu, for gravity in the hip
    frames (``BeliefAttitude``).
    Output ports: tau (N·m, 12); theta_hat (m, 4 K), the model's link lengths.
    """

    def __init__(self, nominal: NominalModel, theta, gains: ComputedTorque = ComputedTorque()):
        super().__init__()
        self._plant = believed_legs(nominal, theta)
        model_context = self._plant.CreateDefaultContext()
        self._gains = scaled(gains, Similarity.of(nominal.description)).validate()
        plant = self._plant
        self._feet = [plant.GetFrameByName(f"{leg}_foot") for leg in LEG_NAMES]
        self._hips = [plant.GetFrameByName(f"{leg}_hip_frame") for leg in LEG_NAMES]
        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.v_input = self.DeclareVectorInputPort("v", NUM_JOINTS)
        self.x_foot_input = self.DeclareVectorInputPort("x_foot", NUM_JOINTS)
        self.xdot_foot_input = self.DeclareVectorInputPort("xdot_foot", NUM_JOINTS)
        self.F_des_input = self.DeclareVectorInputPort("F_des", NUM_JOINTS)
        self.x_des_input = self.DeclareVectorInputPort("x_des", 3 * NUM_JOINTS)
        self._attitude = BeliefAttitude(self, nominal)
        self._theta = np.asarray(theta, dtype=float).reshape(NUM_LEGS, -1)
        self._weights, self._off_axis = nominal.gravity_weights()
        self._g_W = np.array([0.0, 0.0, -nominal.gravity])
        self._model_context = self.DeclareCacheEntry(
            "model_context",
            ValueProducer(allocate=Value(model_context).Clone,
                          calc=self._calc_model_context),
            {self.q_input.ticket(), self.v_input.ticket()})
        self.tau_output = self.DeclareVectorOutputPort(
            "tau", NUM_JOINTS, self._calc_tau,
            prerequisites_of_calc={self.all_input_ports_ticket()})
        self.theta_hat_output = declare_constant_output(
            self, "theta_hat", np.asarray(theta, dtype=float).ravel())

    def _calc_model_context(self, context, abstract_value):
        plant = self._plant
        model_context = abstract_value.get_mutable_value()
        plant.SetPositions(model_context, self.q_input.Eval(context))
        plant.SetVelocities(model_context, self.v_input.Eval(context))

    def _calc_tau(self, context, output):
        g = self._gains
        plant = self._plant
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
        if not self._attitude.level:
            # The model's gravity is the level trunk's; τ_g is linear in g,
            # so the tilt's part is the gravity torque of g_B − g_W.
            g_delta = self._attitude.gravity_B(context, self._g_W) - self._g_W
            tau = tau - leg_gravity_torque(
                self.q_input.Eval(context).reshape(NUM_LEGS, 3), self._theta, self._weights,
                g_delta, off_axis=self._off_axis).ravel()
        output.SetFromVector(tau - load)
