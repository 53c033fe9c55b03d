"""The trunk's state from the IMU and the legs, as a legged robot estimates it.

Two filters, one update per plant step (belief side: the gyro, the
accelerometer, the feet as ``foot_sensing`` gives them, the measured
contact flags, the nominal hip positions and foot radius; nothing of the
plant):

* attitude: a Mahony complementary filter on SO(3). The gyro, less its
  estimated bias b̂, is integrated; the accelerometer's direction u (the
  specific force of a trunk that does not accelerate points up), low-passed
  over ``accel_filter_s`` first, corrects it through e = u × v̂, v̂ = R̂ᵀ e_z
  the believed up in the trunk frame, once the trunk's own acceleration
  (the Kalman filter's velocity rate, low-passed alike) is taken out of it:
  R̂ ← R̂ exp((ω − b̂ + k_P e) h),
  b̂ ← b̂ − k_I e h. A filtered sample whose magnitude is off g by more than
  ``accel_gate`` is not trusted. The low-pass matters: gating the raw
  samples of a vibrating trunk keeps those that happen to point up and
  biases the estimate toward level (measured: a chattering stance whose
  trunk rolled 11° while its estimate stayed level). The
  accelerometer sees gravity only: roll and pitch are observable, yaw is
  not (it is the gyro's integral and drifts with its bias).
* position and velocity: the linear Kalman filter of MIT's Cheetah
  software and legged_control, state x = [p_WB, v_WB, p_WF (4 × 3)] in the
  world: the process is the accelerometer rotated by R̂ plus gravity; each
  foot gives three measurements of p_WF − p_WB = R̂ (p_BH + x_foot), three of
  v_WB = −R̂ (ω × (p_BH + x_foot) + ẋ_foot) and its height (the foot radius
  on flat ground, its centre's height on the believed terrain below its
  estimate otherwise); a foot the contact flags call up keeps its kinematics
  but its velocity and height are inflated by ``swing_inflation`` and its
  position becomes a random walk of ``foot_swing_std``. The horizontal
  position is observable only relative to the feet: it drifts as the feet
  are re-placed (reported per metre walked). A foot's sphere rolls on the
  ground as its shank turns (``foot_rolling``): its centre then moves at
  v_WF = ω_WF × r n (ω_WF the foot's angular velocity, from the gyro and the
  joint rates: the ab/ad rate about x, the pitch and knee rates about the
  rotated y; n the believed ground's normal), which the prediction adds to
  each foot on the ground and its velocity measurement to v_WB; held still,
  the rolling reads as the trunk moving back (≈ 3 % of the distance walked
  by the paper robot). With diagonal noise the 28
  measurements are applied one at a time (the same estimate as the batch
  update, without a 28 × 28 inverse).

The estimate starts at the belief's designed stance (level over the world
origin, or parallel to a slope: ``NominalModel.R_WB_design``, the trunk's
start), its height from the feet at initialization.
"""

from dataclasses import dataclass

import numba
import numpy as np
from pydrake.math import RotationMatrix

from quad_drake.conventions import NUM_JOINTS, NUM_LEGS
from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.leg_chain import foot_turn
from quad_drake.terrain import foot_centre_heights, is_level_plane
from quad_drake.plant.leg_kinematics import trunk_rotation

# The estimator's state: quaternion (w, x, y, z) of R̂_WB, b̂ (rad/s), the
# low-passed specific force (m/s², trunk frame) and trunk acceleration
# (m/s², world), x = [p_WB, v_WB, p_WF] (18) and its covariance (18 × 18).
_Q, _BIAS, _ACCEL, _A_W, _X, _P = 0, 4, 7, 10, 13, 31
STATE_SIZE = _P + 18 * 18


@dataclass
class TrunkEstimator:
    """The trunk state estimator's gains and noise model (module docstring)."""

    # Mahony proportional gain k_P (1/s): the accelerometer's bandwidth.
    attitude_kp: float = 1.0
    # Mahony integral gain k_I (1/s²), the gyro bias's estimation.
    attitude_ki: float = 0.2
    # Time constant of the accelerometer's low-pass for the attitude (s).
    accel_filter_s: float = 0.1
    # Largest |‖a‖ − g| / g of a filtered sample that corrects the attitude.
    accel_gate: float = 0.2
    # Process noise of the trunk's acceleration (m/s² per √Hz).
    accel_process_std: float = 0.5
    # Random walk of a foot on the ground (m/√s), and of one in the air.
    foot_stance_std: float = 0.002
    foot_swing_std: float = 10.0
    # Measurement noise of a foot's position relative to the trunk (m), of
    # the trunk velocity it implies (m/s) and of its height (m).
    foot_position_std: float = 0.005
    foot_velocity_std: float = 0.05
    foot_height_std: float = 0.005
    # Factor on the velocity and height variances of a foot flagged up.
    swing_inflation: float = 1.0e4
    # Whether a foot on the ground rolls (module docstring); unset: off
    # the plane z = 0, where the crawl's plan rolls its feet too
    # (``Crawl.foot_rolling``), and not on it (the estimates as they were).
    foot_rolling: bool | None = None

    def validate(self):
        """Raises ValueError naming the first unusable field."""
        for name in ("attitude_kp", "attitude_ki", "accel_filter_s", "accel_gate",
                     "accel_process_std",
                     "foot_stance_std", "foot_swing_std", "foot_position_std",
                     "foot_velocity_std", "foot_height_std", "swing_inflation"):
            value = getattr(self, name)
            if not 0 <= value < np.inf:
                raise ValueError(f"{name}: must be a finite number >= 0, got {value}")
        for name in ("foot_position_std", "foot_velocity_std", "foot_height_std"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name}: must be > 0, got {getattr(self, name)}")
        if not self.swing_inflation >= 1:
            raise ValueError(f"swing_inflation: must be >= 1, got {self.swing_inflation}")
        return self

    def parameters(self) -> np.ndarray:
        return np.array([self.attitude_kp, self.attitude_ki, self.accel_gate,
                         self.accel_process_std, self.foot_stance_std, self.foot_swing_std,
                         self.foot_position_std, self.foot_velocity_std,
                         self.foot_height_std, self.swing_inflation, self.accel_filter_s])


@numba.njit(cache=True)
def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


@numba.njit(cache=True)
def _rotate(R, v):
    """R v (numba's @ needs SciPy's BLAS)."""
    return np.array([R[0, 0] * v[0] + R[0, 1] * v[1] + R[0, 2] * v[2],
                     R[1, 0] * v[0] + R[1, 1] * v[1] + R[1, 2] * v[2],
                     R[2, 0] * v[0] + R[2, 1] * v[1] + R[2, 2] * v[2]])


@numba.njit(cache=True)
def _scalar_update(x, P, i, j, ci, cj, y, variance):
    """The Kalman update of x, P (in place) by y = ci x_i + cj x_j + noise
    (j < 0: y = ci x_i)."""
    n = len(x)
    Ph = ci * P[:, i]
    predicted = ci * x[i]
    if j >= 0:
        Ph = Ph + cj * P[:, j]
        predicted += cj * x[j]
    s = ci * Ph[i] + variance
    if j >= 0:
        s += cj * Ph[j]
    gain = Ph / s
    innovation = y - predicted
    for a in range(n):
        x[a] += gain[a] * innovation
    for a in range(n):
        for b in range(n):
            P[a, b] -= gain[a] * Ph[b]


@numba.njit(cache=True)
def estimate_step(state, h, gyro, accel, r_B, rdot_B, stance, ground, gravity, params,
                  v_roll):
    """The estimator's state after one step of ``h`` s (module docstring):
    the gyro (rad/s) and accelerometer (m/s²) in the trunk frame, the feet
    r_B = p_BH + x_foot (4, 3, m) and their rates (4, 3, m/s) in the trunk
    frame, the contact flags (4), each foot centre's height on the ground
    below it (4, m; the foot radius on flat ground) and g;
    ``TrunkEstimator.parameters()``; each foot's rolling velocity in the
    world (4, 3, m/s; zero without rolling). Compiled."""
    kp, ki, gate, accel_std, stance_std, swing_std = params[:6]
    position_std, velocity_std, height_std, inflation, filter_s = params[6:11]
    out = state.copy()
    # The specific force low-passed (first order, exact for a held sample).
    blend = 1.0 - np.exp(-h / filter_s) if filter_s > 0.0 else 1.0
    filtered = state[_ACCEL:_ACCEL + 3] + blend * (accel - state[_ACCEL:_ACCEL + 3])
    out[_ACCEL:_ACCEL + 3] = filtered
    quaternion = state[_Q:_Q + 4]
    bias = state[_BIAS:_BIAS + 3].copy()
    omega = gyro - bias
    R = trunk_rotation(quaternion)
    corrected = omega.copy()
    # Gravity's direction: the specific force less the trunk's acceleration.
    trunk_accel = state[_A_W:_A_W + 3]
    up = filtered - np.array([R[0, k] * trunk_accel[0] + R[1, k] * trunk_accel[1]
                              + R[2, k] * trunk_accel[2] for k in range(3)])
    norm = np.sqrt(up[0] ** 2 + up[1] ** 2 + up[2] ** 2)
    if abs(norm - gravity) <= gate * gravity and norm > 0.0:
        up_B = np.array([R[2, 0], R[2, 1], R[2, 2]])
        error = _cross(up / norm, up_B)
        corrected = corrected + kp * error
        bias = bias - ki * h * error
    # q ← q ⊗ exp(ω h / 2).
    angle = np.sqrt(corrected[0] ** 2 + corrected[1] ** 2 + corrected[2] ** 2) * h
    w, a, b, c = quaternion[0], quaternion[1], quaternion[2], quaternion[3]
    if angle > 0.0:
        s = np.sin(0.5 * angle) / (angle / h)
        dw, dx, dy, dz = np.cos(0.5 * angle), s * corrected[0], s * corrected[1], s * corrected[2]
    else:
        dw, dx, dy, dz = 1.0, 0.0, 0.0, 0.0
    q_new = np.array([w * dw - a * dx - b * dy - c * dz, w * dx + a * dw + b * dz - c * dy,
                      w * dy - a * dz + b * dw + c * dx, w * dz + a * dy - b * dx + c * dw])
    q_new /= np.sqrt(np.sum(q_new ** 2))
    R = trunk_rotation(q_new)
    out[_Q:_Q + 4] = q_new
    out[_BIAS:_BIAS + 3] = bias

    # The Kalman filter's prediction: x ← A x + B a_W, P ← A P Aᵀ + Q.
    x = state[_X:_X + 18].copy()
    P = state[_P:].copy().reshape(18, 18)
    a_W = _rotate(R, accel)
    a_W[2] -= gravity
    for k in range(3):
        x[k] += h * x[3 + k] + 0.5 * h * h * a_W[k]
        x[3 + k] += h * a_W[k]
    # A = I + h E, E moving v into p: A P Aᵀ = P + h (E P + P Eᵀ) + h² E P Eᵀ.
    EPE = P[3:6, 3:6].copy()
    EP = P[3:6, :].copy()
    for k in range(3):
        for m in range(18):
            P[k, m] += h * EP[k, m]
    for m in range(18):
        for k in range(3):
            P[m, k] += h * EP[k, m]
    for k in range(3):
        for m in range(3):
            P[k, m] += h * h * EPE[k, m]
    # White acceleration noise: Q_pp = σ² h³/3, Q_pv = σ² h²/2, Q_vv = σ² h.
    for k in range(3):
        P[k, k] += accel_std ** 2 * h ** 3 / 3.0
        P[k, 3 + k] += accel_std ** 2 * h ** 2 / 2.0
        P[3 + k, k] += accel_std ** 2 * h ** 2 / 2.0
        P[3 + k, 3 + k] += accel_std ** 2 * h
    for foot in range(4):
        walk = stance_std if stance[foot] > 0.5 else swing_std
        for k in range(3):
            P[6 + 3 * foot + k, 6 + 3 * foot + k] += walk ** 2 * h
            if stance[foot] > 0.5:
                x[6 + 3 * foot + k] += h * v_roll[foot, k]

    # The feet's measurements, one at a time.
    for foot in range(4):
        r_W = _rotate(R, r_B[foot])
        v_W = -_rotate(R, _cross(omega, r_B[foot]) + rdot_B[foot])
        if stance[foot] > 0.5:
            v_W += v_roll[foot]
        scale = 1.0 if stance[foot] > 0.5 else inflation
        for k in range(3):
            _scalar_update(x, P, 6 + 3 * foot + k, k, 1.0, -1.0, r_W[k], position_std ** 2)
        for k in range(3):
            _scalar_update(x, P, 3 + k, -1, 1.0, 0.0, v_W[k], scale * velocity_std ** 2)
        _scalar_update(x, P, 6 + 3 * foot + 2, -1, 1.0, 0.0, ground[foot],
                       scale * height_std ** 2)
    P = 0.5 * (P + P.T)
    rate = (x[3:6] - state[_X + 3:_X + 6]) / h
    out[_A_W:_A_W + 3] = trunk_accel + blend * (rate - trunk_accel)
    out[_X:_X + 18] = x
    out[_P:] = P.ravel()
    return out


def initial_state(r_B, ground, params, gravity, R_WB=None, p_xy=(0.0, 0.0)) -> np.ndarray:
    """At the attitude ``R_WB`` (None: level, yaw 0) over the horizontal
    point ``p_xy`` (m), at the height the feet ``r_B`` (4, 3, m, trunk
    frame) give with their centres at the heights ``ground`` (4, m: the
    believed terrain's, a foot radius on flat ground), at rest (the
    accelerometer's filter at ``gravity``, m/s²)."""
    state = np.zeros(STATE_SIZE)
    if R_WB is None:
        state[_Q] = 1.0
        state[_ACCEL + 2] = gravity
    else:
        state[_Q:_Q + 4] = RotationMatrix(R_WB).ToQuaternion().wxyz()
        state[_ACCEL:_ACCEL + 3] = R_WB[2] * gravity
        r_B = r_B @ R_WB.T
    height = float(np.mean(ground)) - float(np.mean(r_B[:, 2]))
    x = np.zeros(18)
    x[:2] = p_xy
    x[2] = height
    x[6:] = (r_B + x[:3]).ravel()
    state[_X:_X + 18] = x
    P = np.diag(np.concatenate([np.full(3, 1e-4), np.full(3, 1e-4),
                                np.full(12, params[6] ** 2)]))
    state[_P:] = P.ravel()
    return state


def rpy_of_quaternion(q) -> np.ndarray:
    """Roll, pitch, yaw (rad) of a quaternion (w, x, y, z), as Drake's
    ``RollPitchYaw`` defines them."""
    w, x, y, z = q
    roll = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return np.array([roll, pitch, yaw])


class TrunkStateEstimator(WitnessFreeLeafSystem):
    """The trunk's pose and velocity from measured signals (module docstring).

    Input ports:
      omega_B (rad/s): the gyro (3).
      accel_B (m/s²): the accelerometer's specific force (3).
      x_foot (m), xdot_foot (m/s): the feet in the hip frames (12 each), as
        the belief's foot sensing gives them.
      contact (4): the belief's contact flags.
      q (rad), v (rad/s): the joint encoders (12 each), read only where the
        feet roll.
    Output ports (the estimate after the last plant step):
      p_WB_est (m): the trunk frame origin in the world (3).
      v_WB_est (m/s): its velocity in the world (3).
      rpy_WB_est (rad): roll, pitch, yaw (yaw unobservable: the gyro's
        integral).
      omega_B_est (rad/s): the gyro's current sample less the estimated
        bias (3; direct feedthrough from omega_B).
      state: the whole state (``STATE_SIZE``), for tests.
    """

    def __init__(self, config: TrunkEstimator, period, nominal):
        super().__init__()
        self._params = config.validate().parameters()
        self._period = float(period)
        self._foot_radius = float(nominal.foot_radius)
        # The believed ground where it is more than the plane z = 0: each
        # foot's height measurement is its centre's height there.
        self._terrain = None if is_level_plane(nominal.terrain) else nominal.terrain
        self._flat_ground = np.full(NUM_LEGS, self._foot_radius)
        self._p_BH = nominal.p_BH()
        # Where it starts: the belief's designed stance (None: level over
        # the world origin).
        self._R_WB0 = nominal.designed_tilt()
        self._p_xy0 = nominal.stance_p_WB()[:2]
        self._gravity = float(nominal.gravity)
        self._rolling = (self._terrain is not None if config.foot_rolling is None
                         else bool(config.foot_rolling))
        self._no_rolling = np.zeros((NUM_LEGS, 3))
        self.omega_B_input = self.DeclareVectorInputPort("omega_B", 3)
        self.accel_B_input = self.DeclareVectorInputPort("accel_B", 3)
        self.x_foot_input = self.DeclareVectorInputPort("x_foot", NUM_JOINTS)
        self.xdot_foot_input = self.DeclareVectorInputPort("xdot_foot", NUM_JOINTS)
        self.contact_input = self.DeclareVectorInputPort("contact", NUM_LEGS)
        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.v_input = self.DeclareVectorInputPort("v", NUM_JOINTS)
        self._state_index = self.DeclareDiscreteState(STATE_SIZE)
        self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)
        state = {self.xd_ticket()}
        for name, size, calc in (
                ("p_WB_est", 3, lambda s: s[_X:_X + 3]),
                ("v_WB_est", 3, lambda s: s[_X + 3:_X + 6]),
                ("rpy_WB_est", 3, lambda s: rpy_of_quaternion(s[_Q:_Q + 4]))):
            self.DeclareVectorOutputPort(
                name, size, lambda context, output, calc=calc: output.SetFromVector(
                    calc(context.get_discrete_state(self._state_index).value())),
                prerequisites_of_calc=state)
        # The rate is the current gyro sample less the estimated bias: a
        # step's delay on it cost the balance QP its roll stability at high
        # gains (measured in the crawl).
        self.DeclareVectorOutputPort(
            "omega_B_est", 3, lambda context, output: output.SetFromVector(
                self.omega_B_input.Eval(context) - context.get_discrete_state(
                    self._state_index).value()[_BIAS:_BIAS + 3]),
            prerequisites_of_calc={self.xd_ticket(), self.omega_B_input.ticket()})
        self.DeclareStateOutputPort("state", self._state_index)

    def _feet_B(self, context):
        return (self._p_BH + self.x_foot_input.Eval(context).reshape(NUM_LEGS, 3),
                self.xdot_foot_input.Eval(context).reshape(NUM_LEGS, 3))

    def _initialize(self, context, discrete_state):
        r_B, _ = self._feet_B(context)
        p_WF = (r_B if self._R_WB0 is None else r_B @ self._R_WB0.T) + np.append(self._p_xy0, 0.0)
        discrete_state.set_value(initial_state(r_B, self._ground(p_WF), self._params,
                                               self._gravity, self._R_WB0, self._p_xy0))

    def _ground(self, p_WF):
        """Each foot centre's height (4, m) on the believed terrain below
        the world points ``p_WF`` (4, 3)."""
        if self._terrain is None:
            return self._flat_ground
        return foot_centre_heights(self._terrain, p_WF[:, :2], self._foot_radius)

    def _rolling_velocities(self, context, state, p_WF):
        """Each foot's v_WF = ω_WF × r n (4, 3, m/s; module docstring)."""
        if not self._rolling:
            return self._no_rolling
        q = self.q_input.Eval(context).reshape(NUM_LEGS, 3)
        qdot = self.v_input.Eval(context).reshape(NUM_LEGS, 3)
        omega_B = self.omega_B_input.Eval(context) - state[_BIAS:_BIAS + 3]
        omega_leg = foot_turn(q[:, 0], qdot[:, 0], qdot[:, 1] + qdot[:, 2])
        omega_W = (omega_B + omega_leg) @ trunk_rotation(state[_Q:_Q + 4]).T
        normals = (np.tile([0.0, 0.0, 1.0], (NUM_LEGS, 1)) if self._terrain is None
                   else np.array([self._terrain.normal_at(p[:2]) for p in p_WF]))
        return self._foot_radius * np.cross(omega_W, normals)

    def _update(self, context, discrete_state):
        r_B, rdot_B = self._feet_B(context)
        state = context.get_discrete_state(self._state_index).value()
        p_WF = state[_X + 6:_X + 18].reshape(NUM_LEGS, 3)
        discrete_state.set_value(estimate_step(
            state, self._period,
            self.omega_B_input.Eval(context), self.accel_B_input.Eval(context),
            r_B, rdot_B, self.contact_input.Eval(context), self._ground(p_WF),
            self._gravity, self._params, self._rolling_velocities(context, state, p_WF)))
