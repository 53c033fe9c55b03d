"""The wrench the feet must supply, and its balance matrix (paper Sec. III).

Belief side: computed from measured joint angles and foot positions, the
measured push, and the ``NominalModel`` (with the believed terrain's contact
frames); the trunk frame's lever arms are turned into the world by the
belief's R_WB (``quad_drake.trunk_attitude``: none where the trunk is level
by design, the paper's premise).
"""

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import ValueProducer

from quad_drake.framework import WitnessFreeLeafSystem
from quad_drake.statics import flat_grasp_matrix, grasp_matrix
from quad_drake.control.kernels import foot_positions
from quad_drake.control.kinematics import POSITION_TABLES, foot_position
from quad_drake.conventions import LEG_SIDES, NUM_JOINTS, NUM_LEGS
from quad_drake.leg_chain import leg_kinematics
from quad_drake.control.nominal_model import NominalModel
from quad_drake.trunk_attitude import BeliefAttitude


class NominalCom:
    """p_BC(q): the robot's CoM in the trunk frame from the nominal masses (m).

    The trunk's own CoM is believed at ``NominalModel.trunk_com_B``, each
    link's where ``NominalModel.com_scales`` puts it. Link positions are
    linear in the lengths, so each leg's first moment is m_leg p_BH +
    A(q) (θ ∘ ω) with the legs' weights ω (``NominalModel.gravity_weights``)
    plus the off-axis part's chain: one kinematic pass (two off the axis)."""

    def __init__(self, nominal: NominalModel):
        masses = np.asarray(nominal.link_masses, dtype=float)
        weights, self._off_axis = nominal.gravity_weights()
        self._weighted = nominal.theta() * weights
        self._table = POSITION_TABLES[self._weighted.shape[1]]
        # The hips' share of the legs' first moment, and the trunk's own.
        p_BH = nominal.p_BH()
        legs = (masses.sum() * p_BH.sum(axis=0) if masses.size == 3
                else nominal.leg_masses().sum(axis=1) @ p_BH)
        self._fixed_moment = legs + nominal.trunk_mass * np.asarray(nominal.trunk_com_B, float)
        self._total_mass = nominal.total_mass()
        # Each link's CoM as the kinematics sees it (``NominalModel.com_scales``).
        scales, self._link_residuals = nominal.com_scales()
        self._link_lengths = nominal.theta()[:, None, :] * scales
        self._p_BH = p_BH
        self.link_masses = nominal.leg_masses()

    def __call__(self, q) -> np.ndarray:
        q = np.asarray(q, dtype=float).reshape(NUM_JOINTS)
        legs = foot_positions(q, self._weighted, LEG_SIDES, self._table).sum(axis=0)
        if self._off_axis is not None:
            legs = legs + leg_kinematics(q, self._off_axis)[0].sum(axis=0)
        return (self._fixed_moment + legs) / self._total_mass

    def link_positions(self, q) -> np.ndarray:
        """Each leg link's CoM in B (n, 4, 3, 3) (m; legs, links ab/ad,
        thigh, shank) at the leg joint angles q (n, 12) (rad)."""
        q = np.asarray(q, dtype=float).reshape(-1, NUM_JOINTS)
        n = len(q)
        rows = q.reshape(-1, 3)
        out = np.empty((n, NUM_LEGS, 3, 3))
        for k in range(3):
            out[:, :, k] = self._p_BH + foot_position(
                rows, np.tile(self._link_lengths[:, k], (n, 1)),
                np.tile(LEG_SIDES, n)).reshape(n, NUM_LEGS, 3)
            if np.any(self._link_residuals[:, k]):
                offsets = np.zeros((NUM_LEGS, 4, 3))
                offsets[:, k + 1] = self._link_residuals[:, k]
                out[:, :, k] += [leg_kinematics(q_i, offsets)[0] for q_i in q]
        return out


def contact_points_C(p_BH, x_foot, p_BC, foot_bottom, R_WB=None) -> np.ndarray:
    """p_CF (4, 3, m): each foot's contact point relative to the CoM C in
    the world, from the hips ``p_BH``, the feet in the hip frames
    ``x_foot`` and C ``p_BC`` (trunk frame), turned by the trunk's attitude
    ``R_WB`` (None: level), the contact ``foot_bottom`` below each foot
    centre in the world."""
    if R_WB is None:
        return p_BH + x_foot + foot_bottom - p_BC
    return (p_BH + x_foot - p_BC) @ R_WB.T + foot_bottom


PUSH_KNOWLEDGE = ("measured", "estimated", "unknown")


class DesiredWrench(WitnessFreeLeafSystem):
    """W = m a_d − (gravity wrench + push wrench) about the nominal CoM C,
    with m the nominal mass and a_d the trunk's planned acceleration, plus
    the swinging legs' planned momentum rate.

    What the push wrench is depends on ``push_knowledge``: ``measured`` (the
    paper's assumption) takes the force from a sensor at the push's point
    ``p_BQ``; ``estimated`` takes a whole wrench estimated from the measured
    signals (``PushObserver``); ``unknown`` takes none.

    Input ports:
      q (rad): measured joint positions (12).
      x_foot (m): measured foot centres in the hip frames (12).
      a_WB_des (m/s²): the trunk's planned acceleration (3), the motion's.
      w_legs_des: the rate of the legs' planned momentum beyond the
        trunk's acceleration, [force (N); moment about C (N·m)] (the
        motion's; zero but for the crawl), added to W.
      rpy_WB_est (rad, ``attitude_source`` imu only): the trunk estimate's
        roll and pitch (``BeliefAttitude``).
      f_ext_W (N, measured only): the measured push force at ``p_BQ``.
      w_ext_C (estimated only): the estimated push wrench [force (N);
        moment about C (N·m)].
    Output ports:
      W: [force (N); moment about C (N·m)], what the feet must supply (6).
      G: the 6 × 12 balance matrix for these feet, row-major (72), of their
        forces in their believed contact frames (``NominalModel.contact_frames``,
        the world's on flat ground): G_i = [R_i; [p_i]× R_i], eqs. (12)–(14).
      p_CF (m): the feet's contact points relative to C (12), world frame.
      w_ext_C: the push wrench W assumes, [force (N); moment about C (N·m)].
    """

    def __init__(self, nominal: NominalModel, p_BQ, push_knowledge="measured"):
        super().__init__()
        if push_knowledge not in PUSH_KNOWLEDGE:
            raise ValueError(f"push_knowledge: expected one of {', '.join(PUSH_KNOWLEDGE)}, "
                             f"got {push_knowledge!r}")
        self._com = NominalCom(nominal)
        self._p_BQ = np.asarray(p_BQ, dtype=float).reshape(3)
        self._mass = nominal.total_mass()
        self._weight = np.array([0.0, 0.0, -self._mass * nominal.gravity])
        self._foot_bottom = np.array([0.0, 0.0, -nominal.foot_radius])
        self._p_BH = nominal.p_BH()
        # The feet's believed contact frames (None on flat ground).
        self._R_WC = nominal.contact_frames()
        self.q_input = self.DeclareVectorInputPort("q", NUM_JOINTS)
        self.x_foot_input = self.DeclareVectorInputPort("x_foot", NUM_JOINTS)
        self.a_WB_input = self.DeclareVectorInputPort("a_WB_des", 3)
        self._attitude = BeliefAttitude(self, nominal)
        # The CoM changes with q only, not with the (time-varying) push.
        self._com_cache = self.DeclareCacheEntry(
            "p_BC", ValueProducer(allocate=Value(np.zeros(3)).Clone,
                                  calc=self._calc_com),
            {self.q_input.ticket()})
        if push_knowledge == "measured":
            self.f_ext_input = self.DeclareVectorInputPort("f_ext_W", 3)
            push = {self.q_input.ticket(), self.f_ext_input.ticket()} | self._attitude.tickets
            calc_push = self._calc_measured_push
        elif push_knowledge == "estimated":
            self.w_ext_input = self.DeclareVectorInputPort("w_ext_C", 6)
            push = {self.w_ext_input.ticket()}
            calc_push = self._calc_estimated_push
        else:
            push = {self.nothing_ticket()}
            calc_push = self._calc_no_push
        geometry = {self.q_input.ticket(), self.x_foot_input.ticket()} | self._attitude.tickets
        # p_CF (4, 3) and G (6, 12), which the G and p_CF outputs share.
        self._geometry_cache = self.DeclareCacheEntry(
            "feet", ValueProducer(
                allocate=Value((np.zeros((NUM_LEGS, 3)), np.zeros((6, NUM_JOINTS)))).Clone,
                calc=self._calc_geometry),
            geometry)
        # The push wrench [force; moment about C], which W and the w_ext_C
        # output share.
        self._push_cache = self.DeclareCacheEntry(
            "w_ext_C", ValueProducer(allocate=Value(np.zeros(6)).Clone, calc=calc_push),
            push)
        self.w_ext_output = self.DeclareVectorOutputPort(
            "w_ext_C", 6, lambda context, output: output.SetFromVector(
                self._push_cache.Eval(context)),
            prerequisites_of_calc={self._push_cache.ticket()})
        # The legs' planned momentum rate: what the feet supply to swing the
        # legs, beyond m a_d.
        self.w_legs_input = self.DeclareVectorInputPort("w_legs_des", 6)
        self.W_output = self.DeclareVectorOutputPort(
            "W", 6, self._calc_W, prerequisites_of_calc={
                self._push_cache.ticket(), self.a_WB_input.ticket(), self.w_legs_input.ticket()})
        self.G_output = self.DeclareVectorOutputPort(
            "G", 6 * NUM_JOINTS, self._calc_G, prerequisites_of_calc=geometry)
        self.p_CF_output = self.DeclareVectorOutputPort(
            "p_CF", NUM_JOINTS, self._calc_p_CF, prerequisites_of_calc=geometry)

    def _calc_com(self, context, abstract_value):
        abstract_value.set_value(self._com(self.q_input.Eval(context)))

    def _calc_geometry(self, context, abstract_value):
        p_BC = self._com_cache.Eval(context)
        x_foot = self.x_foot_input.Eval(context).reshape(NUM_LEGS, 3)
        p_CF = contact_points_C(self._p_BH, x_foot, p_BC, self._foot_bottom,
                                None if self._attitude.level else self._attitude.R_WB(context))
        abstract_value.set_value((p_CF, flat_grasp_matrix(p_CF) if self._R_WC is None
                                  else grasp_matrix(p_CF, self._R_WC)))

    def _calc_measured_push(self, context, abstract_value):
        p_BC = self._com_cache.Eval(context)
        f_ext = self.f_ext_input.Eval(context)
        r = self._p_BQ - p_BC
        if not self._attitude.level:
            r = self._attitude.R_WB(context) @ r
        abstract_value.set_value(np.concatenate([f_ext, [
            r[1] * f_ext[2] - r[2] * f_ext[1],
            r[2] * f_ext[0] - r[0] * f_ext[2],
            r[0] * f_ext[1] - r[1] * f_ext[0]]]))

    def _calc_estimated_push(self, context, abstract_value):
        abstract_value.set_value(self.w_ext_input.Eval(context).copy())

    def _calc_no_push(self, context, abstract_value):
        abstract_value.set_value(np.zeros(6))

    def _calc_W(self, context, output):
        w_ext = self._push_cache.Eval(context)
        force = self._mass * self.a_WB_input.Eval(context) - self._weight - w_ext[:3]
        output.SetFromVector(np.concatenate([force, -w_ext[3:]])
                             + self.w_legs_input.Eval(context))

    def _calc_G(self, context, output):
        output.SetFromVector(self._geometry_cache.Eval(context)[1].ravel())

    def _calc_p_CF(self, context, output):
        output.SetFromVector(self._geometry_cache.Eval(context)[0].ravel())
