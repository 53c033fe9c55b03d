"""Meshcat visualization: robot, contact forces and the push, recorded offline."""

import numpy as np
from pydrake.geometry import Cylinder, Meshcat, MeshcatParams, MeshcatVisualizer, MeshcatVisualizerParams, Rgba, Sphere
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.meshcat import ContactVisualizer, ContactVisualizerParams
from pydrake.systems.framework import EventStatus

from quad_drake.framework import WitnessFreeLeafSystem


def start_meshcat() -> Meshcat:
    """A Meshcat server bound to localhost only (recordings are offline)."""
    return Meshcat(MeshcatParams(host="localhost"))


# Meshcat's default perspective camera: 75° of vertical field of view.
_FIELD_OF_VIEW = np.radians(75.0)


def walk_camera(p_WB, robot_size, azimuth_deg=-70.0, elevation_deg=20.0, margin=1.15):
    """A camera pose that frames a whole run: the camera's position and its
    target in the world (m), for ``Meshcat.SetCameraPose``.

    ``p_WB`` (N, 3) is the trunk's path (m) and ``robot_size`` (m) the radius
    of a sphere about the trunk that holds the robot. The target is the
    path's centre; the camera looks at it from ``azimuth_deg`` about the
    world's z (from +x; -70°: from the robot's left, a little ahead, for a
    walk along +x) and ``elevation_deg`` above the horizontal, far enough
    that a sphere holding the path and the robot fills the field of view
    up to ``margin``. A recording replays one camera target (Meshcat keeps
    the last call, and its orbit target is a fixed world point), so the
    frame holds the whole walk rather than following the trunk.
    """
    p_WB = np.atleast_2d(np.asarray(p_WB, dtype=float))
    if not np.all(np.isfinite(p_WB)) or robot_size <= 0.0:
        raise ValueError("walk_camera needs a finite path and a positive robot size")
    low, high = p_WB.min(axis=0), p_WB.max(axis=0)
    target = 0.5 * (low + high)
    radius = 0.5 * float(np.linalg.norm(high - low)) + float(robot_size)
    distance = margin * radius / np.sin(0.5 * _FIELD_OF_VIEW)
    azimuth, elevation = np.radians(azimuth_deg), np.radians(elevation_deg)
    direction = np.array([np.cos(azimuth) * np.cos(elevation),
                          np.sin(azimuth) * np.cos(elevation), np.sin(elevation)])
    return target + distance * direction, target


def robot_size(description) -> float:
    """The radius (m) of a sphere about the trunk frame that holds the
    standing robot: the farthest hip and a leg's reach below it."""
    return float(np.linalg.norm(description.p_BH, axis=1).max() + description.stance_height)


class PushArrowVisualizer(WitnessFreeLeafSystem):
    """Draws f_ext as a red arrow whose tip is at the application point.

    Input ports:
      f_ext_W (N): the push force in the world, e.g.
        ``DisturbanceSource.f_ext_output``.
      p_WQ (m): its application point in the world.
    The arrow length is |f| / ``newtons_per_meter``; every publish is also
    recorded when the Meshcat is recording.
    """

    def __init__(self, meshcat, publish_period, newtons_per_meter=30.0,
                 path="/push"):
        super().__init__()
        self._meshcat = meshcat
        self._path = path
        self._newtons_per_meter = float(newtons_per_meter)
        self.f_ext_input = self.DeclareVectorInputPort("f_ext_W", 3)
        self.p_WQ_input = self.DeclareVectorInputPort("p_WQ", 3)
        self.DeclarePeriodicPublishEvent(publish_period, 0.0, self._publish)
        shaft = f"{path}/shaft"
        meshcat.SetObject(shaft, Cylinder(0.015, 1.0), Rgba(0.9, 0.1, 0.1, 1))
        meshcat.SetTransform(shaft, RigidTransform([0.0, 0.0, -0.5]))
        meshcat.SetObject(f"{path}/tip", Sphere(0.03), Rgba(0.9, 0.1, 0.1, 1))

    def _publish(self, context):
        f_W = self.f_ext_input.Eval(context)
        magnitude = np.linalg.norm(f_W)
        t = context.get_time()
        visible = magnitude > 1e-3
        self._meshcat.SetProperty(self._path, "visible", bool(visible), t)
        if visible:
            R_WA = RotationMatrix.MakeFromOneVector(f_W, 2)
            self._meshcat.SetTransform(
                self._path, RigidTransform(R_WA, self.p_WQ_input.Eval(context)), t)
            length = magnitude / self._newtons_per_meter
            self._meshcat.SetProperty(
                f"{self._path}/shaft", "scale", [1.0, 1.0, length], t)
            self._meshcat.SetTransform(
                f"{self._path}/shaft",
                RigidTransform([0.0, 0.0, -0.5 * length]), t)
        return EventStatus.Succeeded()


class PlanVisualizer(WitnessFreeLeafSystem):
    """Draws what the belief plans: a dynamic gait's footholds (yellow
    spheres) and, with the convex MPC, the CoM path its last solve predicts
    (small blue spheres); recorded with the Meshcat's recording.

    Input ports:
      footholds (m, 12): the gait's targets in the world.
      p_WC_predicted (m, 3N; optional): the MPC's predicted CoM path.
    """

    def __init__(self, meshcat, publish_period, radius, horizon=0, path="/plan"):
        super().__init__()
        self._meshcat = meshcat
        self._path = path
        self._horizon = horizon
        self.DeclareVectorInputPort("footholds", 12)
        for leg in range(4):
            meshcat.SetObject(f"{path}/foothold_{leg}", Sphere(radius), Rgba(0.95, 0.8, 0.1, 0.8))
        if horizon:
            self.DeclareVectorInputPort("p_WC_predicted", 3 * horizon)
            for k in range(horizon):
                meshcat.SetObject(f"{path}/mpc_{k}", Sphere(0.4 * radius),
                                  Rgba(0.2, 0.4, 0.95, 0.8))
        self.DeclarePeriodicPublishEvent(publish_period, 0.0, self._publish)

    def _publish(self, context):
        t = context.get_time()
        footholds = self.GetInputPort("footholds").Eval(context).reshape(4, 3)
        for leg, p in enumerate(footholds):
            self._meshcat.SetTransform(f"{self._path}/foothold_{leg}", RigidTransform(p), t)
        if self._horizon:
            points = self.GetInputPort("p_WC_predicted").Eval(context).reshape(-1, 3)
            for k, p in enumerate(points):
                self._meshcat.SetTransform(f"{self._path}/mpc_{k}", RigidTransform(p), t)
        return EventStatus.Succeeded()


def add_plan_visualization(builder, meshcat, publish_period, signals: dict, radius):
    """A ``PlanVisualizer`` of the motion's footholds (and the MPC's path,
    where ``signals`` has it), where the motion has footholds."""
    if "footholds" not in signals:
        return None
    predicted = signals.get("p_WC_predicted")
    plan = builder.AddNamedSystem("plan_visualizer", PlanVisualizer(
        meshcat, publish_period, radius, 0 if predicted is None else predicted.size() // 3))
    builder.Connect(signals["footholds"], plan.GetInputPort("footholds"))
    if predicted is not None:
        builder.Connect(predicted, plan.GetInputPort("p_WC_predicted"))
    return plan


def add_visualization(builder, handles, disturbance, meshcat, publish_period):
    """Robot geometry, contact-force arrows and the push arrow."""
    MeshcatVisualizer.AddToBuilder(
        builder, handles.scene_graph, meshcat,
        MeshcatVisualizerParams(publish_period=publish_period))
    ContactVisualizer.AddToBuilder(
        builder, handles.plant, meshcat,
        ContactVisualizerParams(publish_period=publish_period,
                                newtons_per_meter=200.0, radius=0.01))
    push = builder.AddNamedSystem(
        "push_visualizer", PushArrowVisualizer(meshcat, publish_period))
    builder.Connect(disturbance.f_ext_output, push.f_ext_input)
    builder.Connect(disturbance.p_WQ_output, push.p_WQ_input)
