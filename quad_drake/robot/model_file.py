"""A robot's model file as its maker published it: package URLs resolved,
the URDF adapted in memory to what Drake's parser and the leg class need.

``add_robot_model(parser, robot)`` is the one way the project reads a
model, for the description and for the truth's plant alike:

* packages: ``package://name/...`` resolves through the shipped models
  (``quad_drake``), ``robot.packages`` ({name: folder}), ``ROS_PACKAGE_PATH``
  and installed distributions that ship robot data (``ROBOT_DATA``:
  example-robot-data's folder, found through ``importlib.metadata`` and
  added by the name its URLs use, which is not its ``package.xml``'s).
  Nothing is written anywhere.
* a URDF's text is filtered before parsing (the file is never edited):
  - collision geometry (``robot.collision``): ``feet``, the default, keeps
    the spheres on each foot's link group (the knee's child and the links
    fixed to it) and drops every other collision element: the project's
    contact is the feet's on the terrain, the rest of a published file's
    geometry (STL and DAE meshes Drake's point contact cannot read, boxes
    on the shanks) touches the ground only in a fall, which the run monitor
    stops. ``all`` keeps the rest too (a fall then lands on the trunk and
    the shanks), each mesh Drake cannot read converted once by trimesh
    (pycollada for DAE) to an OBJ in the user's cache folder (platformdirs,
    keyed by the file's content). Either way a foot is a sphere: a foot
    group's other collision geometry is dropped, and one without a sphere
    gets one of ``robot.foot_radius`` at the foot link's origin (required
    then, named in the error);
  - a leg joint without a ``<transmission>`` gets one (an actuator with the
    joint's ``<limit effort>``; a joint without one is an error naming it);
    ``robot.effort_limits`` (12, leg-major, N·m) replace the file's;
  - mesh file names that are paths become file:// URIs (the text is parsed
    from memory, where Drake takes a mesh by URI only).
* placeholders a file carries — inertias that no body can have (a
  principal moment negative or above the sum of the other two: a 1e-6
  filler in every entry), effort limits of 1000 N·m or more, position
  limits of 10 rad or more — and Drake's own warnings while parsing
  (counted by kind) are named in one warning line per model, once per
  process.

An SDFormat or MJCF file is read as it is (packages resolved only).
"""

import importlib.metadata
import logging
import os
import warnings
import xml.etree.ElementTree as ET
from collections import Counter
from importlib.resources import files
from pathlib import Path

import numpy as np

from quad_drake.conventions import LEG_NAMES
from quad_drake.files import write_atomically

# Installed distributions that ship robot data: distribution -> (the package
# name their URLs use, the folder inside the distribution).
ROBOT_DATA = {"example-robot-data": ("example-robot-data", "cmeel.prefix/share/example-robot-data")}
_DRAKE_NS = "http://drake.mit.edu"
_WARNED = set()


def package_xml_path() -> str:
    """The installed ``package.xml`` of the shipped models (package ``quad_drake``)."""
    return str(files("quad_drake.models").joinpath("package.xml"))


def configure_packages(package_map, robot):
    """Adds to Drake's ``package_map`` every source of packages of the
    module docstring; ValueError naming ``robot.packages`` if a folder is
    missing."""
    package_map.AddPackageXml(package_xml_path())
    for name, folder in (robot.packages or {}).items():
        if not Path(folder).is_dir():
            raise ValueError(f"robot.packages.{name}: no folder {folder!r}")
        if not package_map.Contains(name):
            package_map.Add(name, str(Path(folder).resolve()))
    if os.environ.get("ROS_PACKAGE_PATH"):
        package_map.PopulateFromRosPackagePath()
    for distribution, (name, folder) in ROBOT_DATA.items():
        if package_map.Contains(name):
            continue
        try:
            path = Path(importlib.metadata.distribution(distribution).locate_file(folder))
        except importlib.metadata.PackageNotFoundError:
            continue
        if path.is_dir():
            package_map.Add(name, str(path))


def model_path(package_map, model, field="robot.model") -> Path:
    """The file a ``robot.model`` (or ``field``) path or package URL names;
    ValueError if it does not resolve or does not exist."""
    if model.startswith("package://"):
        package, _, rest = model[len("package://"):].partition("/")
        if not package_map.Contains(package):
            raise ValueError(f"{field}: cannot read {model!r}: unknown package {package!r} "
                             f"(known: {', '.join(sorted(package_map.GetPackageNames()))}; add "
                             f"it with robot.packages or ROS_PACKAGE_PATH)")
        path = Path(package_map.GetPath(package)) / rest
    elif "://" in model:
        raise ValueError(f"{field}: cannot read {model!r}: only file paths and "
                         f"package:// URLs are read")
    else:
        path = Path(model)
    if not path.is_file():
        raise ValueError(f"{field}: cannot read {model!r}: no file {str(path)!r}")
    return path


def standing_pose(package_map, srdf) -> dict:
    """{joint name: angle (rad, the model's)} of the SRDF's group_state
    "standing", else its first; ValueError naming ``robot.srdf``."""
    path = model_path(package_map, srdf, "robot.srdf")
    try:
        states = ET.parse(path).getroot().findall("group_state")
    except ET.ParseError as e:
        raise ValueError(f"robot.srdf: cannot read {srdf!r}: {e}") from None
    state = next((s for s in states if s.get("name") == "standing"), states[0] if states
                 else None)
    if state is None:
        raise ValueError(f"robot.srdf: {srdf!r} has no group_state to stand in")
    return {joint.get("name"): float(joint.get("value").split()[0])
            for joint in state.findall("joint") if joint.get("value")}


def add_robot_model(parser, robot):
    """Adds ``robot``'s model (a resolved ``Robot``) to ``parser``'s plant
    (module docstring); returns its model instance. ValueError of one line
    naming the field if it cannot be read."""
    configure_packages(parser.package_map(), robot)
    path = model_path(parser.package_map(), robot.model)
    gathered = _GatheredWarnings()
    drake_log = logging.getLogger("drake")
    drake_log.addHandler(gathered)
    propagate, drake_log.propagate = drake_log.propagate, False
    try:
        if path.suffix.lower() == ".urdf":
            root = filtered_urdf(path, robot, parser.package_map())
            gathered.placeholders = placeholders(root)
            instances = parser.AddModelsFromString(ET.tostring(root, encoding="unicode"),
                                                   "urdf")
        else:
            instances = parser.AddModels(str(path))
    except ValueError:
        raise
    except Exception as error:  # Drake raises RuntimeError with its own message.
        raise ValueError(f"robot.model: cannot read {robot.model!r}: "
                         f"{str(error).splitlines()[0]}") from None
    finally:
        drake_log.removeHandler(gathered)
        drake_log.propagate = propagate
    gathered.report(robot.model)
    if len(instances) != 1:
        raise ValueError(f"robot.model: {robot.model!r} holds {len(instances)} models, not one")
    return instances[0]


class _GatheredWarnings(logging.Handler):
    """Drake's parser warnings, counted by kind (the text after the file
    position, to its first colon or full stop), and the model's
    ``placeholders``: reported in one line, once per model."""

    def __init__(self):
        super().__init__(logging.WARNING)
        self.kinds = Counter()
        self.placeholders = []

    def emit(self, record):
        message = record.getMessage()
        kind = message.split(" warning: ", 1)[-1].split(":")[0].split(". ")[0]
        self.kinds[" ".join(kind.split())[:100]] += 1

    def report(self, model):
        parts = list(self.placeholders)
        if self.kinds:
            parts.append("Drake's parser warned " + ", ".join(
                f"{count}× {kind}" for kind, count in self.kinds.items()))
        if parts and model not in _WARNED:
            _WARNED.add(model)
            warnings.warn(f"robot.model {model}: " + "; ".join(parts), stacklevel=4)


def placeholders(root) -> list:
    """Phrases naming a URDF's placeholder inertias and limits (module
    docstring), empty if it has none."""
    inertias, efforts, positions = [], [], []
    for link in root.findall("link"):
        inertia = link.find("inertial/inertia")
        if inertia is None:
            continue
        get = lambda name: float(inertia.get(name, "0"))  # noqa: E731
        I = np.array([[get("ixx"), get("ixy"), get("ixz")], [get("ixy"), get("iyy"), get("iyz")],
                      [get("ixz"), get("iyz"), get("izz")]])
        moments = np.linalg.eigvalsh(I)
        scale = max(abs(moments).max(), 1e-300)
        if moments.min() < -1e-12 * scale or moments.max() > (
                moments.sum() - moments.max()) * (1.0 + 1e-9) + 1e-12 * scale:
            inertias.append(link.get("name"))
    for joint in root.findall("joint"):
        limit = joint.find("limit")
        if limit is None or joint.get("type") not in ("revolute", "prismatic"):
            continue
        if float(limit.get("effort", "0")) >= 1000.0:
            efforts.append(joint.get("name"))
        if max(abs(float(limit.get("lower", "0"))), abs(float(limit.get("upper", "0")))) >= 10.0:
            positions.append(joint.get("name"))
    phrases = []
    for what, names in (("inertias no body can have", inertias),
                        ("effort limits ≥ 1000 N·m", efforts),
                        ("position limits ≥ 10 rad", positions)):
        if names:
            phrases.append(f"placeholder {what} on {len(names)} "
                           f"({', '.join(names[:4])}{', ...' if len(names) > 4 else ''})")
    return phrases


def _foot_groups(root, robot):
    """Per leg the links of its foot group: the knee joint's child and every
    link fixed to it (URDF names; empty if the knee is not a joint)."""
    joints = {j.get("name"): j for j in root.findall("joint")}
    fixed_children = {}
    for joint in joints.values():
        if joint.get("type") == "fixed":
            fixed_children.setdefault(joint.find("parent").get("link"), []).append(
                joint.find("child").get("link"))
    groups = {}
    for leg in LEG_NAMES:
        knee = joints.get(robot.legs[leg][2])
        group = []
        if knee is not None:
            stack = [knee.find("child").get("link")]
            while stack:
                link = stack.pop(0)
                group.append(link)
                stack += fixed_children.get(link, [])
        groups[leg] = group
    return groups


def _sphere_collision(name, radius):
    collision = ET.Element("collision", name=name)
    ET.SubElement(collision, "origin", xyz="0 0 0", rpy="0 0 0")
    ET.SubElement(ET.SubElement(collision, "geometry"), "sphere", radius=repr(float(radius)))
    return collision


def filtered_urdf(path, robot, package_map=None):
    """The root element of the URDF at ``path`` filtered for ``robot``
    (``package_map`` resolves the meshes ``collision: all`` converts)."""
    ET.register_namespace("drake", _DRAKE_NS)
    path = Path(path)
    root = ET.parse(path).getroot()
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename", "")
        if filename and "://" not in filename:
            # Parsed from a string, Drake takes a mesh by URI only.
            mesh.set("filename", (path.parent / filename).resolve().as_uri())
    _unique_materials(root)
    links = {link.get("name"): link for link in root.findall("link")}
    groups = _foot_groups(root, robot)
    feet = {link for group in groups.values() for link in group}
    for name, link in links.items():
        for collision in link.findall("collision"):
            sphere = collision.find("geometry/sphere") is not None
            if name in feet and not sphere or name not in feet and robot.collision == "feet":
                link.remove(collision)
            elif robot.collision == "all":
                mesh = collision.find("geometry/mesh")
                if mesh is not None:
                    mesh.set("filename", convex_readable(mesh.get("filename"), package_map))
    for leg, group in groups.items():
        if not group or any(links[name].find("collision") is not None for name in group
                            if name in links):
            continue
        foot = robot.legs[leg][3]
        if robot.foot_radius is None or foot not in links:
            raise ValueError(f"robot.legs.{leg}: no sphere collision on {', '.join(group)} "
                             f"(a published foot may be a mesh): set robot.foot_radius, a "
                             f"sphere at the foot link's origin")
        links[foot].append(_sphere_collision(f"{foot}_sphere", robot.foot_radius))
    _add_actuators(root, robot)
    return root


def _unique_materials(root):
    """Renames each visual's material that defines a colour under a name
    already defined (HyQ's file redefines "black"; Drake's parser refuses
    it): the visuals keep their own colours."""
    defined = {material.get("name") for material in root.findall("material")}
    for visual in root.iter("visual"):
        material = visual.find("material")
        if material is None or material.find("color") is None and material.find(
                "texture") is None:
            continue
        name, k = material.get("name"), 1
        if name in defined:
            while f"{name}_{k}" in defined:
                k += 1
            name = f"{name}_{k}"
            material.set("name", name)
        defined.add(name)


# The mesh formats Drake's point contact takes (as convex hulls).
_READABLE_MESHES = (".obj", ".vtk", ".gltf")


def convex_readable(filename, package_map=None) -> str:
    """``filename`` (a path or package URL), or the OBJ it was converted to
    where Drake cannot read its format: converted once, by trimesh, into
    the user's cache folder under a digest of its content."""
    path = Path(package_map.ResolveUrl(filename) if "://" in filename else filename)
    if path.suffix.lower() in _READABLE_MESHES:
        return filename
    import hashlib

    import platformdirs
    import trimesh

    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    target = Path(platformdirs.user_cache_dir("quad_drake")) / "meshes" / f"{digest}.obj"
    if not target.exists():
        target.parent.mkdir(parents=True, exist_ok=True)
        try:
            mesh = trimesh.load(path, force="mesh")
        except Exception as error:  # trimesh's own types, one per format
            raise ValueError(f"robot.collision: all: cannot convert {filename!r}: "
                             f"{str(error).splitlines()[0]}") from None
        write_atomically(target, mesh.export(file_type="obj"))
    return target.as_uri()


def _add_actuators(root, robot):
    joints = {j.get("name"): j for j in root.findall("joint")}
    declared = {joint.get("name") for transmission in root.findall("transmission")
                for joint in transmission.findall("joint")}
    limits = robot.effort_limits
    for leg_index, leg in enumerate(LEG_NAMES):
        for k, name in enumerate(robot.legs[leg][:3]):
            joint = joints.get(name)
            if joint is None:
                continue  # the description names the missing joint
            limit = joint.find("limit")
            if limits is not None:
                if limit is None:
                    limit = ET.SubElement(joint, "limit")
                limit.set("effort", repr(float(limits[3 * leg_index + k])))
            if name in declared:
                continue
            effort = float(limit.get("effort", "0")) if limit is not None else 0.0
            if not effort > 0.0:
                raise ValueError(f"robot.legs.{leg}: {name} has no <transmission> and no "
                                 f"<limit effort> to make its actuator of (set "
                                 f"robot.effort_limits)")
            transmission = ET.SubElement(root, "transmission", name=f"{name}_transmission")
            ET.SubElement(transmission, "type").text = "transmission_interface/SimpleTransmission"
            ET.SubElement(ET.SubElement(transmission, "joint", name=name),
                          "hardwareInterface").text = "hardware_interface/EffortJointInterface"
            ET.SubElement(ET.SubElement(transmission, "actuator", name=f"{name}_motor"),
                          "mechanicalReduction").text = "1"
