"""The robot description against Drake's own multibody computations, for
every shipped robot and for a URDF the project never shipped; and the
one-line errors of models that do not fit the leg class."""


import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable

from quad_drake.control.kinematics import foot_jacobian, foot_position, leg_gravity_torque
from quad_drake.control.nominal_model import NominalModel
from quad_drake.forces.balance_qp import composite_inertia
from quad_drake.forces.wrench import NominalCom
from quad_drake.conventions import LEG_NAMES, PAPER_LINK_LENGTHS, P_BH, stance_joint_positions
from quad_drake.leg_chain import leg_kinematics
from quad_drake.robot.config import SHIPPED, Robot
from quad_drake.robot.description import describe
from quad_drake.robot.model_file import configure_packages

from robot_models import published_robot_params

from robot_models import unseen_robot_field, unseen_urdf, unseen_urdf_text

SAMPLES = 200  # random joint configurations per robot (each moves every leg)


@pytest.fixture(scope="module")
def unseen(tmp_path_factory):
    return Robot(**unseen_robot_field(unseen_urdf(tmp_path_factory.mktemp("model") / "unseen.urdf")))


def robots(unseen):
    return [Robot(model=name) for name in SHIPPED] + [unseen]


def drake_plant(description):
    """The model, the file as it is, in a plant of the test's own (no
    geometry: a published file's meshes do not matter to it)."""
    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    configure_packages(parser.package_map(), description.robot)
    model = description.robot.model
    parser.AddModels(url=model) if "://" in model else parser.AddModels(model)
    plant.Finalize()
    return plant


@pytest.fixture(scope="module", params=["paper", "a1", "go1", "unseen",
                                        *published_robot_params()])
def case(request, unseen):
    robot = unseen if request.param == "unseen" else Robot(model=request.param)
    description = describe(robot)
    return description, drake_plant(description)


def tolerances(description, plant):
    """(m, N·m): 1e-12, plus what the file's own joint axes explain where
    they are canonical only to its printed digits (ANYmal C's and HyQ's
    frames turned by 1.57079632679 rad, 4.9e-12 from π/2): three axes off
    by δ move a foot by at most 3 δ times the leg's reach, and a gravity
    torque by 3 δ times the robot's weight times it. Zero δ for every other
    file: 1e-12 as it is."""
    context = plant.CreateDefaultContext()
    B = plant.GetBodyByName(description.trunk_body).body_frame()
    delta = 0.0
    for name, k in zip(description.joint_names, [0, 1, 1] * 4):
        joint = plant.GetJointByName(name)
        axis = plant.CalcRelativeTransform(context, B, joint.frame_on_parent()).rotation(
            ).multiply(joint.revolute_axis())
        delta = max(delta, float(np.linalg.norm(np.delete(axis, k))))
    reach = float(np.max(np.linalg.norm(description.offsets, axis=2).sum(axis=1)))
    weight = description.total_mass * 9.81
    return 1e-12 + 3 * delta * reach, 1e-12 + 3 * delta * weight * reach


def _pose(plant, context, description, q_canonical, rng):
    """Random trunk pose and the model's joints at ``q_canonical``."""
    X_WB = RigidTransform(RotationMatrix.MakeFromOneVector(rng.normal(size=3), 2)
                          .multiply(RotationMatrix.MakeZRotation(rng.uniform(-np.pi, np.pi))),
                          rng.normal(size=3))
    trunk = plant.GetBodyByName(description.trunk_body)
    root = plant.GetBodyByName(description.floating_body)
    X_RootB = plant.CalcRelativeTransform(plant.CreateDefaultContext(), root.body_frame(),
                                          trunk.body_frame())
    plant.SetFreeBodyPose(context, root, X_WB.multiply(X_RootB.inverse()))
    for name, q in zip(description.joint_names, description.to_model(q_canonical)):
        plant.GetJointByName(name).set_angle(context, q)
    return X_WB


def test_feet_and_jacobians_are_drakes_at_random_configurations(case):
    description, plant = case
    tol, _ = tolerances(description, plant)
    context = plant.CreateDefaultContext()
    B = plant.GetBodyByName(description.trunk_body).body_frame()
    rng = np.random.default_rng(0)
    v_start = [plant.GetJointByName(n).velocity_start() for n in description.joint_names]
    for _ in range(SAMPLES):
        q = rng.uniform(-np.pi, np.pi, 12)
        _pose(plant, context, description, q, rng)
        x = foot_position(q.reshape(4, 3), description.theta, description.sides)
        J = foot_jacobian(q.reshape(4, 3), description.theta, description.sides)
        x_chain, J_chain = leg_kinematics(q, np.array(description.offsets))
        for leg in range(4):
            body, p_BodyF = _foot_point(plant, description, leg)
            p_BF = plant.CalcPointsPositions(context, body.body_frame(), p_BodyF, B)[:, 0]
            np.testing.assert_allclose(description.p_BH[leg] + x[leg], p_BF, rtol=0, atol=tol)
            np.testing.assert_allclose(description.p_BH[leg] + x_chain[leg], p_BF, rtol=0,
                                       atol=tol)
            J_full = plant.CalcJacobianTranslationalVelocity(
                context, JacobianWrtVariable.kV, body.body_frame(), p_BodyF, B, B)
            columns = J_full[:, v_start[3 * leg:3 * leg + 3]] * description.joint_signs[
                3 * leg:3 * leg + 3]
            np.testing.assert_allclose(J[leg], columns, rtol=0, atol=tol)
            np.testing.assert_allclose(J_chain[leg], columns, rtol=0, atol=tol)


def _foot_point(plant, description, leg):
    """The foot sphere's body and centre in it, found through the frame the
    description names (its position in the foot frame's body is the
    description's p3 end)."""
    frame = plant.GetFrameByName(description.foot_frames[leg])
    context = plant.CreateDefaultContext()
    for name in description.joint_names:
        plant.GetJointByName(name).set_angle(context, 0.0)
    B = plant.GetBodyByName(description.trunk_body).body_frame()
    p_BF = description.p_BH[leg] + description.offsets[leg, 1:].sum(axis=0)
    X_FB = plant.CalcRelativeTransform(context, frame.body().body_frame(), B)
    return frame.body(), X_FB.multiply(p_BF)


def gravity_samples(description, plant, seed):
    """(q, X_WB, g_B, Drake's canonical gravity torques, plant context) at
    ``SAMPLES`` random configurations and trunk poses."""
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(seed)
    v_start = [plant.GetJointByName(n).velocity_start() for n in description.joint_names]
    g_W = plant.gravity_field().gravity_vector()
    for _ in range(SAMPLES):
        q = rng.uniform(-np.pi, np.pi, 12)
        X_WB = _pose(plant, context, description, q, rng)
        tau_drake = plant.CalcGravityGeneralizedForces(context)[v_start] * description.joint_signs
        yield q, X_WB, X_WB.rotation().inverse().multiply(g_W), tau_drake, context


def test_gravity_torques_are_drakes(case):
    description, plant = case
    _, tol = tolerances(description, plant)
    for q, _, g_B, tau_drake, _ in gravity_samples(description, plant, 1):
        _, J_w = leg_kinematics(q, description.gravity_offsets)
        tau = np.einsum("lij,i->lj", J_w, g_B).ravel()
        np.testing.assert_allclose(tau, tau_drake, rtol=0, atol=tol)


def test_the_belief_without_errors_has_drakes_gravity_torques_and_centre_of_mass(case):
    # The belief's own parametrization (links' CoMs as fractions of their
    # lengths plus off-axis parts, NominalModel.gravity_weights) is exact.
    description, plant = case
    position_tol, torque_tol = tolerances(description, plant)
    nominal = NominalModel().resolve(description)
    weights, off_axis = nominal.gravity_weights()
    com = NominalCom(nominal)
    for q, X_WB, g_B, tau_drake, context in gravity_samples(description, plant, 3):
        tau = leg_gravity_torque(q.reshape(4, 3), nominal.theta(), weights, g_B,
                                 off_axis=off_axis)
        np.testing.assert_allclose(tau.ravel(), tau_drake, rtol=0, atol=torque_tol)
        np.testing.assert_allclose(X_WB.multiply(com(q)),
                                   plant.CalcCenterOfMassPositionInWorld(context),
                                   rtol=0, atol=position_tol)


def test_the_belief_s_composite_inertia_is_drakes_at_the_stance(case):
    # The balance QP's I_B: the believed trunk and links about the whole
    # robot's CoM, which without errors is the model's own.
    description, plant = case
    nominal = NominalModel().resolve(description)
    context = plant.CreateDefaultContext()
    _pose(plant, context, description, description.stance_joint_positions(),
          np.random.default_rng(4))
    B = plant.GetBodyByName(description.trunk_body).body_frame()
    M = plant.CalcSpatialInertia(context, B, plant.GetBodyIndices(
        plant.GetBodyByName(description.trunk_body).model_instance()))
    I_drake = M.Shift(M.get_com()).CalcRotationalInertia().CopyToFullMatrix3()
    I_belief = composite_inertia(nominal, nominal.theta())
    # The paper robot's belief takes its trunk as the box its URDF prints to
    # six decimals (DATASHEETS): 1e-6 kg·m² apart there.
    np.testing.assert_allclose(I_belief, I_drake, rtol=0,
                               atol=1e-5 if description.robot.model.endswith(
                                   "quadruped.urdf") else 1e-12)


def test_mass_and_centre_of_mass_are_drakes(case):
    description, plant = case
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(2)
    assert description.total_mass == pytest.approx(plant.CalcTotalMass(context), abs=1e-12)
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 12)
        X_WB = _pose(plant, context, description, q, rng)
        x_w, _ = leg_kinematics(q, description.gravity_offsets)
        leg_mass = description.link_masses.sum(axis=1)
        com_B = (description.trunk_mass * description.trunk_com_B + x_w.sum(axis=0)
                 + leg_mass @ description.p_BH) / description.total_mass
        np.testing.assert_allclose(X_WB.multiply(com_B),
                                   plant.CalcCenterOfMassPositionInWorld(context),
                                   rtol=0, atol=1e-12)


def test_the_stance_puts_every_foot_a_radius_above_the_ground_below_its_hip(case):
    description, plant = case
    context = plant.CreateDefaultContext()
    trunk = plant.GetBodyByName(description.trunk_body)
    root = plant.GetBodyByName(description.floating_body)
    X_RootB = plant.CalcRelativeTransform(context, root.body_frame(), trunk.body_frame())
    plant.SetFreeBodyPose(context, root, RigidTransform([0, 0, description.stance_height])
                          .multiply(X_RootB.inverse()))
    q = description.stance_joint_positions()
    for name, angle in zip(description.joint_names, description.to_model(q)):
        plant.GetJointByName(name).set_angle(context, angle)
    for leg in range(4):
        body, p_BodyF = _foot_point(plant, description, leg)
        p_WF = plant.CalcPointsPositions(context, body.body_frame(), p_BodyF,
                                         plant.world_frame())[:, 0]
        expected = description.p_BH[leg] + [0.0, description.sides[leg] * description.theta[leg, 0],
                                            0.0]
        np.testing.assert_allclose(p_WF[:2], expected[:2], atol=1e-12)
        assert p_WF[2] == pytest.approx(description.foot_radii[leg], abs=1e-12)
    in_range = ((q >= description.position_lower - 1e-12)
                & (q <= description.position_upper + 1e-12))
    assert in_range.all(), q[~in_range]


def test_the_paper_robot_reproduces_the_conventions_exactly():
    paper = describe(Robot())
    assert np.array_equal(paper.p_BH, P_BH)
    assert np.array_equal(paper.theta, np.tile(PAPER_LINK_LENGTHS, (4, 1)))
    assert np.array_equal(paper.stance_joint_positions(), stance_joint_positions())
    assert paper.total_mass == pytest.approx(29.96, abs=1e-12)
    assert np.all(paper.effort_limits == 500.0)


def test_shipped_robots_have_their_published_numbers():
    a1, go1 = describe(Robot(model="a1")), describe(Robot(model="go1"))
    np.testing.assert_allclose(a1.theta[0], [0.08505, 0.2, 0.2])
    np.testing.assert_allclose(go1.theta[0], [0.08, 0.213, 0.213])
    np.testing.assert_allclose(a1.p_BH[0], [0.183, 0.047, 0.0])
    np.testing.assert_allclose(go1.p_BH[3], [-0.1881, -0.04675, 0.0])
    assert a1.trunk_mass == pytest.approx(4.713) and go1.trunk_mass == pytest.approx(5.204)
    np.testing.assert_allclose(a1.link_masses[2], [0.696, 1.013, 0.226])
    np.testing.assert_allclose(go1.effort_limits[:3], [23.7, 23.7, 35.55])
    np.testing.assert_allclose(a1.velocity_limits, 21.0)
    np.testing.assert_allclose(a1.foot_radii, 0.02)
    np.testing.assert_allclose(a1.reflected_inertias, 0.01)
    # Unitree's file declares FR first: the actuators are still leg-major.
    assert a1.actuator_names[:3] == ("FL_hip_motor", "FL_thigh_motor", "FL_calf_motor")
    assert a1.floating_body == "base" and a1.trunk_body == "trunk"


def test_an_unseen_model_is_read_whatever_its_names_order_and_frames(unseen):
    d = describe(unseen)
    np.testing.assert_allclose(d.theta, np.tile([0.1, 0.3, 0.28], (4, 1)), atol=1e-12)
    np.testing.assert_array_equal(d.sides, [1, -1, 1, -1])
    # The right legs' ab/ad axes are negated in the file.
    np.testing.assert_array_equal(d.joint_signs.reshape(4, 3)[:, 0], [1, -1, 1, -1])
    assert d.floating_body == "root"
    assert d.trunk_mass == pytest.approx(9.5)  # the battery is welded to the torso
    assert d.link_masses[0, 2] == pytest.approx(0.3)  # the shank and its cover
    assert d.actuator_names[:3] == ("lf_haa_drive", "lf_hfe_drive", "lf_kfe_drive")


BAD_MODELS = [
    ([('<joint name="rf_kfe" type="revolute">', '<joint name="rf_kfe" type="prismatic">')],
     "robot.legs.FR: rf_kfe (knee) is a prismatic joint, not revolute"),
    ([('<child link="lh_thigh"/><origin xyz="0 0.1 0" rpy="0 0.3 0"/><axis xyz="0 1 0"/>',
       '<child link="lh_thigh"/><origin xyz="0 0.1 0" rpy="0 0.3 0"/><axis xyz="0 0 1"/>')],
     "robot.legs.RL: lh_hfe (hip pitch) turns about"),
    # The first knee's limit is lf_kfe's (LEGS' order).
    ([('<transmission name="lf_kfe_tr"><type>transmission_interface/SimpleTransmission'
       '</type><joint name="lf_kfe"/><actuator name="lf_kfe_drive"/></transmission>', ''),
      ('<limit effort="40" velocity="20" lower="-2.7" upper="-0.5"/>',
       '<limit velocity="20" lower="-2.7" upper="-0.5"/>')],
     "robot.legs.FL: lf_kfe has no <transmission> and no <limit effort>"),
    ([('<link name="rh_foot"><collision><origin xyz="0 0 0"/><geometry><sphere radius="0.025"/>',
       '<link name="rh_foot"><collision><origin xyz="0 0 0"/><geometry><box size="0.05 0.05 0.05"/>')],
     "robot.legs.RR: no sphere collision on rh_shank, rh_shank_cover, rh_foot"),
]


def test_a_joint_without_a_transmission_is_actuated_within_its_limit_and_a_mesh_foot_is_a_sphere(
        tmp_path):
    # A published file's way: no <transmission>, the foot a mesh (STL, which
    # Drake's point contact cannot read), a placeholder effort limit.
    no_transmission = ('<transmission name="lf_kfe_tr"><type>transmission_interface/'
                       'SimpleTransmission</type><joint name="lf_kfe"/><actuator '
                       'name="lf_kfe_drive"/></transmission>', '')
    mesh_foot = ('<link name="rh_foot"><collision><origin xyz="0 0 0"/><geometry>'
                 '<sphere radius="0.025"/>', '<link name="rh_foot"><collision><origin '
                 'xyz="0 0 0"/><geometry><mesh filename="meshes/foot.stl"/>')
    path = unseen_urdf(tmp_path / "published.urdf", [no_transmission, mesh_foot])
    field = unseen_robot_field(path)
    with pytest.raises(ValueError, match="robot.legs.RR: no sphere collision"):
        describe(Robot(**field))
    limits = [40.0] * 12
    limits[2] = 33.5
    d = describe(Robot(**field, foot_radius=0.02, effort_limits=limits))
    assert d.actuator_names[2] == "lf_kfe_motor"
    assert d.effort_limits[2] == 33.5 and d.effort_limits[5] == 40.0
    np.testing.assert_allclose(d.foot_radii, [0.025, 0.025, 0.025, 0.02])
    # The sphere at the foot link's origin: the same foot centre as the file's.
    unseen_d = describe(Robot(**unseen_robot_field(unseen_urdf(tmp_path / "u.urdf"))))
    np.testing.assert_allclose(d.theta, unseen_d.theta, atol=1e-12)


def test_a_visual_colour_redefining_a_material_name_is_read(tmp_path):
    # HyQ's way: a top-level "black" and a visual's own "black" of another
    # alpha; Drake's parser refuses the file as it is.
    edits = [('<link name="root"/>',
              '<material name="black"><color rgba="0 0 0 1"/></material><link name="root"/>'),
             ('<box size="0.6 0.2 0.12"/></geometry>',
              '<box size="0.6 0.2 0.12"/></geometry><material name="black">'
              '<color rgba="0 0 0 0.9"/></material>')]
    path = unseen_urdf(tmp_path / "colours.urdf", edits)
    d = describe(Robot(**unseen_robot_field(path)))
    unseen_d = describe(Robot(**unseen_robot_field(unseen_urdf(tmp_path / "u.urdf"))))
    np.testing.assert_array_equal(d.theta, unseen_d.theta)


@pytest.mark.parametrize("edits, message", BAD_MODELS)
def test_a_model_that_does_not_fit_is_a_one_line_error_naming_leg_and_joint(
        tmp_path, edits, message):
    path = unseen_urdf(tmp_path / "bad.urdf", edits)
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")) as error:
        describe(Robot(**unseen_robot_field(path)))
    assert "\n" not in str(error.value)


def test_missing_names_and_fields_are_named(tmp_path, unseen):
    field = unseen_robot_field(unseen.model)
    field["legs"]["RL"][1] = "lh_hip_pitch"
    with pytest.raises(ValueError, match=r"robot.legs.RL: no joint 'lh_hip_pitch' \(hip pitch\)"):
        describe(Robot(**field))
    with pytest.raises(ValueError, match="robot.legs: required"):
        describe(Robot(model=unseen.model))
    with pytest.raises(ValueError, match="robot.trunk: no body 'chassis'"):
        describe(Robot(**{**unseen_robot_field(unseen.model), "trunk": "chassis"}))
    with pytest.raises(ValueError, match="robot.model: cannot read"):
        describe(Robot(model=str(tmp_path / "missing.urdf"), legs=field["legs"]))
    with pytest.raises(ValueError, match="robot.knees: must be one of"):
        describe(Robot(model="a1", knees="sideways"))
    # The A1's knees bend one way only: the stance is refused, not flipped.
    with pytest.raises(ValueError, match=r"robot.knees: forward puts FL_calf_joint at "
                                         r"\+1.\d+ rad in the stance, outside its limits"):
        describe(Robot(model="a1", knees="forward"))


@pytest.mark.parametrize("knees, ahead", [
    ("backward", [False, False, False, False]), ("outward", [True, True, False, False]),
    ("inward", [False, False, True, True]), ("forward", [True, True, True, True])])
def test_each_knee_bend_stands_its_knees_where_it_says(knees, ahead, tmp_path):
    """The stance of every bend, by Drake's own kinematics (the unseen
    model with knees free to bend either way): each foot straight below its
    hip pitch axis, each knee ahead of (or behind) it as ``knees`` names."""
    path = tmp_path / "either_way.urdf"
    text = unseen_urdf_text()
    assert text.count('lower="-2.7" upper="-0.5"') == 4
    path.write_text(text.replace('lower="-2.7" upper="-0.5"', 'lower="-2.7" upper="2.7"'))
    description = describe(Robot(**{**unseen_robot_field(path), "knees": knees}))
    plant = drake_plant(description)
    context = plant.CreateDefaultContext()
    q = description.stance_joint_positions()
    for name, angle in zip(description.joint_names, description.to_model(q)):
        plant.GetJointByName(name).set_angle(context, angle)
    trunk = plant.GetBodyByName(description.trunk_body).body_frame()
    for leg, names, knee_ahead in zip(LEG_NAMES, (description.robot.legs[n] for n in LEG_NAMES),
                                      ahead):
        p_hip, p_knee, p_foot = (plant.CalcPointsPositions(context, frame, [0, 0, 0],
                                                           trunk).ravel()
                                 for frame in (plant.GetJointByName(names[1]).frame_on_child(),
                                               plant.GetJointByName(names[2]).frame_on_child(),
                                               plant.GetFrameByName(names[3])))
        # The foot below the hip pitch axis, the knee to the side ``knees`` says.
        assert p_foot[0] == pytest.approx(p_hip[0], abs=1e-9), leg
        assert p_foot[2] < p_knee[2] < p_hip[2], leg
        assert (p_knee[0] > p_hip[0]) == knee_ahead, leg


@pytest.mark.parametrize("knees", ["backward", "outward", "inward", "forward"])
def test_an_srdf_standing_pose_gives_the_knees_bend(knees, tmp_path):
    # The SRDF's standing pose in the model's own angles (the unseen
    # model's knees negate their axes and bend either way), read back as
    # the bend it stands in.
    path = tmp_path / "either_way.urdf"
    path.write_text(unseen_urdf_text().replace('lower="-2.7" upper="-0.5"',
                                               'lower="-2.7" upper="2.7"'))
    field = unseen_robot_field(path)
    stood = describe(Robot(**{**field, "knees": knees}))
    angles = stood.to_model(stood.stance_joint_positions())
    joints = "".join(f'<joint name="{name}" value="{float(angle)!r}"/>'
                     for name, angle in zip(stood.joint_names, angles))
    srdf = tmp_path / "either_way.srdf"
    srdf.write_text(f'<robot name="u"><group_state name="other" group="g"/>'
                    f'<group_state name="standing" group="all">{joints}</group_state></robot>')
    field.pop("knees")
    described_from_srdf = describe(Robot(**field, srdf=str(srdf)))
    assert described_from_srdf.robot.knees == knees
    np.testing.assert_array_equal(described_from_srdf.knee_directions, stood.knee_directions)
    srdf.write_text(srdf.read_text().replace(f'<joint name="{stood.joint_names[2]}"', '<x '))
    with pytest.raises(ValueError, match=f"robot.srdf: its standing pose does not set "
                                         f"{stood.joint_names[2]}"):
        describe(Robot(**field, srdf=str(srdf)))


@pytest.mark.parametrize("name", published_robot_params())
def test_the_published_knees_are_their_srdfs(name):
    # ANYmal, HyQ and Solo-12 stand with the front knees behind and the hind
    # ones ahead; the Unitree robots with every knee behind.
    expected = "inward" if name in ("erd_solo12", "erd_anymal_b", "erd_anymal_c",
                                    "erd_hyq") else "backward"
    assert describe(Robot(model=name)).robot.knees == expected
