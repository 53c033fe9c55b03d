"""Truth to measurement: what the robot's controller is allowed to see.

``QuadrupedSensors`` turns the plant's state and contact results into the
signals a real quadruped would measure (docs/design.md, "Truth and belief"). ``GroundTruth`` exposes
the trunk pose and world foot positions, for logs and tests only; no
controller may consume it.
"""

from dataclasses import dataclass, field

import numba
import numpy as np
from pydrake.common.value import AbstractValue, Value
from pydrake.math import RollPitchYaw
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import ValueProducer

from quad_drake.framework import SplitVector, WitnessFreeLeafSystem
from quad_drake.conventions import NUM_JOINTS, NUM_LEGS
from quad_drake.leg_chain import leg_kinematics
from quad_drake.plant.leg_kinematics import LegGeometry, trunk_rotation


@dataclass
class SensorNoise:
    """Standard deviations of additive Gaussian measurement noise, drawn
    anew at every plant step. The foot positions and velocities, computed
    from the encoders, and the joint-torque reading, computed from the foot
    forces, carry the corresponding noise."""

    # Joint encoders (rad).
    q_std: float = 0.0
    # Joint velocity estimates (rad/s).
    v_std: float = 0.0
    # Each component of each foot force (N).
    force_std: float = 0.0
    # Each axis of the trunk's gyro (rad/s).
    gyro_std: float = 0.0
    # The gyro's constant bias, per axis of the trunk frame (rad/s).
    gyro_bias: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    # Each axis of the IMU's accelerometer (m/s²), from its own random
    # source (every other noise sequence is the same with or without it).
    accel_std: float = 0.0

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("q_std", "v_std", "force_std", "gyro_std", "accel_std"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0):
                raise ValueError(f"{name}: must be a finite number >= 0, got {value}")
        bias = np.asarray(self.gyro_bias, dtype=float)
        if bias.shape != (3,) or not np.all(np.isfinite(bias)):
            raise ValueError(f"gyro_bias: must be 3 finite numbers, got {self.gyro_bias}")
        return self

    def any(self) -> bool:
        """True if the sensors of ``stds()`` draw random noise."""
        return max(self.q_std, self.v_std, self.force_std, self.gyro_std) > 0

    def stds(self) -> np.ndarray:
        """Per-entry std of the ``noise`` input: [q (12), v (12), F (12),
        gyro (3)]."""
        return np.concatenate([np.repeat([self.q_std, self.v_std, self.force_std],
                                         NUM_JOINTS), np.full(3, self.gyro_std)])




class _PlantKinematics(WitnessFreeLeafSystem):
    """Keeps a plant context, updated from the ``plant_state`` input, in a
    cache entry (never an attribute, so that one system serves any number of
    contexts)."""

    def __init__(self, handles):
        super().__init__()
        self._plant = handles.plant
        plant = self._plant
        self.plant_state_input = self.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states())
        self._plant_context_cache = self.DeclareCacheEntry(
            "plant_context",
            ValueProducer(
                allocate=Value(plant.CreateDefaultContext()).Clone,
                calc=self._calc_plant_context),
            {self.plant_state_input.ticket()})
        description = handles.description
        self._trunk_frame = handles.trunk.body_frame()
        # Each foot sphere's centre: a point of the body that carries it.
        self._feet = [(plant.GetBodyByName(body, handles.instance).body_frame(), p_BodyF)
                      for body, p_BodyF in zip(description.foot_bodies,
                                               np.array(description.p_foot_in_body))]

    def _calc_plant_context(self, context, abstract_value):
        self._plant.SetPositionsAndVelocities(
            abstract_value.get_mutable_value(),
            self.plant_state_input.Eval(context))

    def plant_context(self, context):
        return self._plant_context_cache.Eval(context)


# QuadrupedSensors' outputs, in the order of the measurements vector.
MEASUREMENTS = (("q", NUM_JOINTS), ("v", NUM_JOINTS), ("F_meas", NUM_JOINTS),
                ("x_foot_sensor", NUM_JOINTS), ("xdot_foot_sensor", NUM_JOINTS),
                ("tau_contact", NUM_JOINTS), ("omega_B", 3))


def leg_of_foot_body(handles) -> dict:
    """{index of the body carrying a foot sphere: leg index}."""
    plant = handles.plant
    return {plant.GetBodyByName(body, handles.instance).index(): i
            for i, body in enumerate(handles.description.foot_bodies)}


def foot_forces(results: ContactResults, leg_of_body: dict) -> np.ndarray:
    """Ground reaction force on each foot, world frame (4, 3) (N), from the
    plant's contact results and ``leg_of_foot_body``'s map."""
    forces = np.zeros((NUM_LEGS, 3))
    for i in range(results.num_point_pair_contacts()):
        info = results.point_pair_contact_info(i)
        # contact_force() acts on body B; the foot gets its reaction if A.
        leg = leg_of_body.get(info.bodyB_index())
        if leg is not None:
            forces[leg] += info.contact_force()
        leg = leg_of_body.get(info.bodyA_index())
        if leg is not None:
            forces[leg] -= info.contact_force()
    return forces


class Measurements(WitnessFreeLeafSystem):
    """Every measured signal in one vector, in the order of MEASUREMENTS.

    The signals change together, once per plant step, so one output
    computes them all: the kinematics in closed form from the plant's state
    (``quad_drake.plant.leg_kinematics``, no plant context), the forces from
    the contact results."""

    def __init__(self, handles, noise: SensorNoise | None):
        super().__init__()
        plant = handles.plant
        self._q_index = handles.q_index
        self._v_state_index = handles.v_index + plant.num_positions()
        self._geometry = LegGeometry.from_plant(handles)
        self.plant_state_input = self.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states())
        self.contact_results_input = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        tickets = {self.plant_state_input.ticket(),
                   self.contact_results_input.ticket()}
        # Additive noise on [q; v; F; ω_B].
        self._noise_stds = None
        self._no_noise = np.zeros(len(SensorNoise().stds()))
        self._gyro_bias = np.zeros(3) if noise is None else np.asarray(
            noise.gyro_bias, dtype=float)
        if noise is not None and noise.any():
            self._noise_stds = noise.stds()
            self.noise_input = self.DeclareVectorInputPort(
                "noise", len(self._noise_stds))
            tickets.add(self.noise_input.ticket())
        self._leg_of_body = leg_of_foot_body(handles)
        self.measurements_output = self.DeclareVectorOutputPort(
            "measurements", sum(n for _, n in MEASUREMENTS),
            self._calc_measurements, prerequisites_of_calc=tickets)

    def _calc_measurements(self, context, output):
        state = self.plant_state_input.Eval(context)
        geometry = self._geometry
        noise = self._no_noise
        if self._noise_stds is not None:
            noise = self._noise_stds * self.noise_input.Eval(context)
        signs = geometry.joint_signs
        output.SetFromVector(measurement_vector(
            signs * state[self._q_index], signs * state[self._v_state_index],
            foot_forces(self.contact_results_input.Eval(context), self._leg_of_body),
            geometry.offsets, geometry.trunk.quaternion(state), geometry.trunk.omega(state),
            noise, self._gyro_bias))


@numba.njit(cache=True)
def measurement_vector(q, v, forces, offsets, quaternion, omega_WB, noise, gyro_bias):
    """The measurements vector (MEASUREMENTS' order) from the true leg
    joints (12), the feet's forces (4, 3, world frame), the legs' geometry
    (``LegGeometry.offsets``), the trunk's quaternion and ω_WB, the
    additive noise [q; v; F; ω_B] (39; zeros for none) and the gyro's bias
    (3, rad/s): the foot sensor's
    noise is the encoders' through the true J, to first order. Compiled."""
    x, J = leg_kinematics(q, offsets)
    R_WB = trunk_rotation(quaternion)
    out = np.empty(75)
    for leg in range(4):
        for i in range(3):
            e = 3 * leg + i
            out[e] = q[e] + noise[e]
            out[12 + e] = v[e] + noise[12 + e]
            out[24 + e] = forces[leg, i] + noise[24 + e]
    for leg in range(4):
        for i in range(3):
            e = 3 * leg + i
            position = x[leg, i]
            velocity = 0.0
            for j in range(3):
                position += J[leg, i, j] * noise[3 * leg + j]
                velocity += J[leg, i, j] * out[12 + 3 * leg + j]
            out[36 + e] = position
            out[48 + e] = velocity
        # The hip frames are trunk-aligned: Jᵀ (R_WBᵀ F).
        force_B = np.zeros(3)
        for i in range(3):
            for k in range(3):
                force_B[i] += R_WB[k, i] * out[24 + 3 * leg + k]
        for j in range(3):
            torque = 0.0
            for i in range(3):
                torque += J[leg, i, j] * force_B[i]
            out[60 + 3 * leg + j] = torque
    for i in range(3):
        rate = 0.0
        for k in range(3):
            rate += R_WB[k, i] * omega_WB[k]
        out[72 + i] = rate + noise[36 + i] + gyro_bias[i]
    return out


class QuadrupedSensors(SplitVector):
    """Measured signals from the plant (truth).

    Input ports:
      plant_state: the plant's state [q; v] (its ``state`` output).
      contact_results: the plant's ``contact_results`` output.
      noise (only with ``noise`` given): 39 standard-normal samples, e.g.
        from a ``RandomSource``; scaled by ``SensorNoise.stds()``.
    Output ports (12-vectors are leg-major, see ``quad_drake.conventions``):
      q (rad), v (rad/s): leg joint positions and velocities.
      F_meas (N): ground reaction force on each foot, [f_o, f_t, f_n] in the
        world frame; zero (plus noise) for a foot off the ground.
      x_foot_sensor (m), xdot_foot_sensor (m/s): foot centre p_HF and its
        velocity relative to the trunk, expressed in the leg's hip frame H
        (trunk-aligned), as a foot sensor independent of the kinematic
        model would read them (``foot_sensing: exact``, the paper's
        premise), with the encoders' noise through the true Jacobian J. A
        robot without such a sensor computes its feet from q and v through
        its believed lengths instead (``quad_drake.estimation.feet``).
      tau_contact (N·m): the joint torques the measured contact forces
        produce, J_trueᵀ F_meas (a joint-torque-sensor reading; eq. (31)).
      omega_B (rad/s): the trunk's angular velocity in its own frame plus
        the constant ``gyro_bias`` and noise (the IMU's gyro; its
        accelerometer is ``quad_drake.plant.imu``).

    A diagram of ``Measurements``, which computes every signal in one
    vector (the kinematics in closed form, one compiled call per plant
    step), and the ``Selector`` that splits it.
    """

    def __init__(self, handles, noise: SensorNoise | None = None):
        super().__init__(Measurements(handles, noise), MEASUREMENTS)


# GroundTruth's outputs, in the order of TrueKinematics' vector.
TRUTH = (("p_WB", 3), ("rpy_WB", 3), ("p_WF", NUM_JOINTS), ("p_WCoM", 3),
         ("v_slip", NUM_LEGS), ("contact_true", NUM_LEGS), ("x_foot_true", NUM_JOINTS),
         ("v_WB", 3), ("omega_B_true", 3))


class TrueKinematics(_PlantKinematics):
    """GroundTruth's signals in one vector, in the order of TRUTH."""

    def __init__(self, handles):
        super().__init__(handles)
        self._instances = [handles.instance]
        self.contact_results_input = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self._leg_of_body = leg_of_foot_body(handles)
        self._geometry = LegGeometry.from_plant(handles)
        self._q_index = handles.q_index
        self.truth_output = self.DeclareVectorOutputPort(
            "truth", sum(n for _, n in TRUTH), self._calc_truth,
            prerequisites_of_calc={self.plant_state_input.ticket(),
                                   self.contact_results_input.ticket()})

    def _contact_truth(self, context):
        """(slip speeds (4), m/s; 1.0 for a foot with a nonzero contact force
        (4)) from one pass over the contact results."""
        results = self.contact_results_input.Eval(context)
        speeds, touching = [0.0] * NUM_LEGS, [0.0] * NUM_LEGS
        leg_of_body = self._leg_of_body
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            legs = [leg for leg in (leg_of_body.get(info.bodyA_index()),
                                    leg_of_body.get(info.bodyB_index())) if leg is not None]
            if not legs:
                continue
            # Each read of a contact crosses into C++: once per contact.
            slip = info.slip_speed()
            f = info.contact_force()
            pushing = f[0] != 0.0 or f[1] != 0.0 or f[2] != 0.0
            for leg in legs:
                speeds[leg] = max(speeds[leg], slip)
                if pushing:
                    touching[leg] = 1.0
        return np.array(speeds), np.array(touching)

    def _calc_truth(self, context, output):
        plant = self._plant
        plant_context = self.plant_context(context)
        speeds, touching = self._contact_truth(context)
        x_foot, _ = leg_kinematics(self._geometry.joint_signs
                                   * self.plant_state_input.Eval(context)[self._q_index],
                                   self._geometry.offsets)
        trunk = self._trunk_frame.body()
        X_WB = plant.EvalBodyPoseInWorld(plant_context, trunk)
        V_WB = plant.EvalBodySpatialVelocityInWorld(plant_context, trunk)
        output.SetFromVector(np.concatenate(
            [X_WB.translation(), RollPitchYaw(X_WB.rotation()).vector()]
            + [plant.CalcPointsPositions(plant_context, frame, p_BodyF,
                                         plant.world_frame()).ravel()
               for frame, p_BodyF in self._feet]
            + [plant.CalcCenterOfMassPositionInWorld(plant_context, self._instances),
               speeds, touching, x_foot.ravel(), V_WB.translational(),
               X_WB.rotation().inverse() @ V_WB.rotational()]))


class GroundTruth(SplitVector):
    """Trunk pose and world foot positions, for logs and tests only.

    Input ports:
      plant_state: the plant's state [q; v].
      contact_results: the plant's ``contact_results`` output.
    Output ports:
      p_WB (m): the trunk frame's origin in the world (the paper robot's trunk CoM).
      rpy_WB (rad): trunk roll, pitch, yaw.
      p_WF (m): 12, the four foot centres in the world, leg-major.
      p_WCoM (m): the whole robot's centre of mass in the world.
      v_slip (m/s): 4, each foot's slip speed at its ground contact (the
        contact point's tangential velocity; 0 off the ground). A sphere
        foot that rolls moves its centre without slipping.
      contact_true: 4 flags, 1.0 for a foot touching the ground (the
        plant's contact results; the belief's flags come from the measured
        forces, ``quad_drake.estimation.contact``).
      x_foot_true (m): 12, each foot centre p_HF in its hip frame H from
        the true joint angles and lengths (what x_foot should measure).
      v_WB (m/s): the trunk frame origin's velocity in the world.
      omega_B_true (rad/s): the trunk's angular velocity in its own frame
        (what the gyro measures without bias and noise).
    """

    def __init__(self, handles):
        super().__init__(TrueKinematics(handles), TRUTH)
