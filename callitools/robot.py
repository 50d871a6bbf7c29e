"""A robot arm writes the character: kinematics and the writing plan (thesis chapter 5).

The thesis ran its strokes on a KUKA LWR 4+ (chapter 5, Figs. 5.3 and 5.7).
This module rebuilds that arm from its published Denavit-Hartenberg
parameters, places a sheet of paper in front of it, and turns the strokes of
a character into a joint trajectory by inverse kinematics:

1. :func:`load_robot` -- the KUKA LWR 4+ (a URDF generated from the DH table by
   :func:`kuka_lwr4_urdf` and shipped in ``callitools/data/robots/``), or any
   arm of example-robot-data (``"panda"``, ``"ur5"``, ...), each with a frame
   ``brush_tip`` at the end of a brush;
2. :class:`Paper` -- where the sheet lies and how large the character is;
3. :func:`writing_targets` -- stroke points (px) and widths to brush-tip
   positions: a wider stroke is a deeper press (:class:`PressCalibration`),
   and between strokes the brush retreats, travels and approaches;
4. :func:`solve_ik` / :func:`plan_writing` -- damped-least-squares closed-loop
   IK on the ``brush_tip`` Jacobian, 5-D task (position, brush axis down), the
   redundancy pushing away from joint limits, warm-started along the path;
   time stamps from the writing speed, stretched where a joint would be too
   fast.

Pinocchio is imported inside the functions, so ``import callitools`` stays
cheap.

References
----------
Thesis chapter 5 (the KUKA LWR draws the character), Fig. 5.7.
R. Bischoff et al., "The KUKA-DLR Lightweight Robot arm", ISR/ROBOTIK 2010
(the DH table).
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InputError, UnreachableError, require
from .strokes import Stroke

# ---------------------------------------------------------------- the KUKA LWR 4+ from its DH table


@dataclass(frozen=True)
class DHParameters:
    """Standard Denavit-Hartenberg table of a serial arm (one entry per joint).

    ``T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`` maps frame ``i`` to frame
    ``i - 1``; frame 0 is the base (z up), frame ``n`` the flange.
    """

    d: tuple[float, ...]
    a: tuple[float, ...]
    alpha: tuple[float, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    velocity: tuple[float, ...]
    effort: tuple[float, ...]


_DEG = np.pi / 180.0

#: KUKA LWR 4+: d in m, limits +-170 deg (joints 1, 3, 5, 7) and +-120 deg (2, 4, 6),
#: joint speeds from the data sheet (110, 110, 128, 128, 204, 184, 184 deg/s).
KUKA_LWR4 = DHParameters(
    d=(0.3105, 0.0, 0.4, 0.0, 0.39, 0.0, 0.078),
    a=(0.0,) * 7,
    alpha=(np.pi / 2, -np.pi / 2, -np.pi / 2, np.pi / 2, np.pi / 2, -np.pi / 2, 0.0),
    lower=tuple(-v * _DEG for v in (170, 120, 170, 120, 170, 120, 170)),
    upper=tuple(v * _DEG for v in (170, 120, 170, 120, 170, 120, 170)),
    velocity=tuple(v * _DEG for v in (110, 110, 128, 128, 204, 184, 184)),
    effort=(176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0),
)


def dh_transform(theta: float, d: float, a: float, alpha: float) -> NDArray[np.float64]:
    """One standard DH step ``Rz(theta) Tz(d) Tx(a) Rx(alpha)`` as a 4x4 matrix."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([
        [ct, -st * ca, st * sa, a * ct],
        [st, ct * ca, -ct * sa, a * st],
        [0.0, sa, ca, d],
        [0.0, 0.0, 0.0, 1.0],
    ])


def dh_forward(q: ArrayLike, dh: DHParameters = KUKA_LWR4) -> NDArray[np.float64]:
    """Flange pose (4x4, frame n in frame 0): the product of the DH steps."""
    T = np.eye(4)
    for qi, d, a, al in zip(np.asarray(q, dtype=float), dh.d, dh.a, dh.alpha):
        T = T @ dh_transform(qi, d, a, al)
    return T


KUKA_ORANGE = (1.0, 0.4, 0.0, 1.0)
KUKA_GREY = (0.55, 0.57, 0.6, 1.0)
KUKA_DARK = (0.2, 0.2, 0.22, 1.0)

# Simple shapes per URDF link k (k = 0 is the base): (kind, size, z-centre, colour).
# URDF link k sits at DH frame k-1 turned by q_k, so its z axis is joint k's axis
# and the column up to the next joint lies along it (length d_k).
_LWR_SHAPES: dict[int, list[tuple[str, tuple[float, ...], float, tuple[float, ...]]]] = {
    0: [("cylinder", (0.085, 0.11), 0.055, KUKA_DARK)],
    1: [("cylinder", (0.07, 0.2005), 0.11 + 0.2005 / 2, KUKA_ORANGE),
        ("cylinder", (0.072, 0.02), 0.12, KUKA_GREY)],
    2: [("sphere", (0.075,), 0.0, KUKA_ORANGE)],
    3: [("cylinder", (0.065, 0.4), 0.2, KUKA_ORANGE), ("cylinder", (0.067, 0.02), 0.2, KUKA_GREY)],
    4: [("sphere", (0.068,), 0.0, KUKA_ORANGE)],
    5: [("cylinder", (0.058, 0.39), 0.195, KUKA_ORANGE), ("cylinder", (0.06, 0.02), 0.2, KUKA_GREY)],
    6: [("sphere", (0.06,), 0.0, KUKA_ORANGE)],
    7: [("cylinder", (0.045, 0.07), 0.035, KUKA_GREY)],
}


def _rpy_x(alpha: float) -> str:
    return f"{alpha:.17g} 0 0"


def kuka_lwr4_urdf(dh: DHParameters = KUKA_LWR4) -> str:
    """The URDF text of the KUKA LWR 4+, generated from its DH table.

    Link ``lwr_link_k`` is DH frame ``k-1`` rotated by ``q_k`` about its z axis;
    joint ``k+1`` is placed at ``Tz(d_k) Tx(a_k) Rx(alpha_k)`` in it, so the
    product of URDF joint transforms equals the DH product exactly. The last
    link ``flange`` is DH frame 7. The shipped file
    ``callitools/data/robots/kuka_lwr4.urdf`` is this text (a test checks).
    """
    lines = ['<?xml version="1.0"?>', "<!-- generated by callitools.robot.kuka_lwr4_urdf() from the standard DH table"
             " of the KUKA LWR 4+; do not edit by hand -->", '<robot name="kuka_lwr4">']
    colours = {"kuka_orange": KUKA_ORANGE, "kuka_grey": KUKA_GREY, "kuka_dark": KUKA_DARK}
    names = {v: k for k, v in colours.items()}
    for name, rgba in colours.items():
        lines.append(f'  <material name="{name}"><color rgba="{" ".join(f"{c:g}" for c in rgba)}"/></material>')
    n = len(dh.d)
    for k in range(n + 1):
        lines.append(f'  <link name="lwr_link_{k}">')
        for kind, size, zc, rgba in _LWR_SHAPES.get(k, []):
            geom = (f'<cylinder radius="{size[0]:g}" length="{size[1]:g}"/>' if kind == "cylinder"
                    else f'<sphere radius="{size[0]:g}"/>')
            lines.append(f'    <visual><origin xyz="0 0 {zc:g}" rpy="0 0 0"/><geometry>{geom}</geometry>'
                         f'<material name="{names[rgba]}"/></visual>')
            lines.append(f'    <collision><origin xyz="0 0 {zc:g}" rpy="0 0 0"/><geometry>{geom}</geometry>'
                         "</collision>")
        mass = 2.0 if 0 < k <= n else 4.0
        lines.append(f'    <inertial><mass value="{mass:g}"/><origin xyz="0 0 0"/>'
                     '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>')
        lines.append("  </link>")
    lines.append('  <link name="flange"/>')
    for k in range(1, n + 1):
        if k == 1:
            xyz, rpy = "0 0 0", "0 0 0"
        else:
            xyz, rpy = f"{dh.a[k - 2]:.17g} 0 {dh.d[k - 2]:.17g}", _rpy_x(dh.alpha[k - 2])
        lines += [
            f'  <joint name="lwr_joint_{k}" type="revolute">',
            f'    <parent link="lwr_link_{k - 1}"/><child link="lwr_link_{k}"/>',
            f'    <origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="0 0 1"/>',
            f'    <limit lower="{dh.lower[k - 1]:.17g}" upper="{dh.upper[k - 1]:.17g}" '
            f'velocity="{dh.velocity[k - 1]:.17g}" effort="{dh.effort[k - 1]:g}"/>',
            "  </joint>",
        ]
    lines += [
        '  <joint name="flange_joint" type="fixed">',
        f'    <parent link="lwr_link_{n}"/><child link="flange"/>',
        f'    <origin xyz="{dh.a[n - 1]:.17g} 0 {dh.d[n - 1]:.17g}" rpy="{_rpy_x(dh.alpha[n - 1])}"/>',
        "  </joint>",
        "</robot>",
    ]
    return "\n".join(lines) + "\n"


def write_kuka_lwr4_urdf(path: str | Path | None = None) -> Path:
    """Write :func:`kuka_lwr4_urdf` to ``path`` (default: the package data file)."""
    out = Path(path) if path is not None else Path(__file__).parent / "data" / "robots" / "kuka_lwr4.urdf"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(kuka_lwr4_urdf(), encoding="utf-8")
    return out


# ---------------------------------------------------------------- loading arms


@dataclass(frozen=True)
class ArmSpec:
    """How to load one arm: its source, the frame the brush is mounted on, joints to lock."""

    source: str  # "urdf" (package data), "erd" (example-robot-data) or "rtb" (rtb-data)
    name: str  # file stem or loader name
    mount_frame: str  # the flange frame the brush holder sits on
    mount_offset: float = 0.0  # m along the mount z axis to where the brush starts
    locked_joints: tuple[str, ...] = ()
    home: tuple[float, ...] | None = None  # a posture with the brush pointing down


ARMS: dict[str, ArmSpec] = {
    "kuka_lwr4": ArmSpec("urdf", "kuka_lwr4", "flange", 0.0, (),
                         (0.0, -1.0, 0.0, 1.4, 0.0, -0.75, 0.0)),
    "panda": ArmSpec("erd", "panda", "panda_hand_tcp", -0.03, ("panda_finger_joint1", "panda_finger_joint2"),
                     (0.0, 0.45, 0.0, -2.03, 0.0, 2.48, 0.77)),
    "ur3": ArmSpec("erd", "ur3", "tool0", 0.0, (), (-0.32, -1.66, 2.45, -2.37, -1.57, 0.0)),
    "ur5": ArmSpec("erd", "ur5", "tool0", 0.0, (), (-0.18, -1.12, 1.78, -2.23, -1.57, 0.0)),
    "ur10": ArmSpec("erd", "ur10", "tool0", 0.0, (), (-0.28, -1.33, 2.32, -2.56, -1.57, 0.0)),
    "xarm7": ArmSpec("erd", "xarm7", "link_eef", 0.0, (), (0.0, 0.74, 0.0, 1.48, 0.0, 0.74, 0.0)),
    "iiwa14": ArmSpec("rtb", "lbr_iiwa_14_r820", "tool0", 0.0, (),
                      (0.0, 0.99, 0.0, -1.48, 0.0, 0.67, 0.0)),
}


@dataclass(frozen=True)
class BrushSpec:
    """The brush in the holder: its length decides where ``brush_tip`` is."""

    length: float = 0.12  # m from the mount to the tip
    handle_radius: float = 0.007
    head_length: float = 0.03  # the hair at the end
    head_radius: float = 0.006


def robot_names() -> tuple[str, ...]:
    """Names :func:`load_robot` accepts."""
    return tuple(ARMS)


def load_robot(name: str = "kuka_lwr4", *, brush: BrushSpec | None = None) -> Any:
    """Load an arm with a brush and a ``brush_tip`` frame.

    Parameters
    ----------
    name : str
        ``"kuka_lwr4"`` (the thesis's KUKA LWR 4+, from its DH table), an arm
        of example-robot-data (``"panda"``, ``"ur3"``, ``"ur5"``, ``"ur10"``,
        ``"xarm7"``), or ``"iiwa14"`` (KUKA LBR iiwa 14 with its real meshes,
        needs ``pip install rtb-data``).
    brush : BrushSpec, optional
        Brush length and shape (default 12 cm).

    Returns
    -------
    pinocchio.RobotWrapper
        ``model``, ``visual_model``, ``collision_model``; frames ``flange``
        (DH frame 7 for the LWR) and ``brush_tip`` (on the flange z axis at
        the brush length); ``q0`` a posture with the brush pointing down.

    Raises
    ------
    InputError
        For an unknown name (the message lists the known ones).
    """
    if name not in ARMS:
        raise InputError(f"unknown robot {name!r}: choose one of {', '.join(ARMS)}")
    spec = ARMS[name]
    brush = brush or BrushSpec()
    pin = require("pinocchio", "pin", "the robot")
    if spec.source == "urdf":
        path = files("callitools").joinpath("data", "robots", f"{spec.name}.urdf")
        robot = pin.RobotWrapper.BuildFromURDF(str(path), [str(Path(str(path)).parent)])
    elif spec.source == "erd":
        erd = require("example_robot_data", "example-robot-data-loaders", f"the robot {name!r}")
        robot = erd.load(spec.name)
    else:
        robot = _load_rtb(spec)
    if spec.locked_joints:
        ids = [robot.model.getJointId(j) for j in spec.locked_joints]
        robot = robot.buildReducedRobot(ids, pin.neutral(robot.model))
    _add_brush(robot, spec, brush)
    robot.q0 = np.array(spec.home, dtype=float) if spec.home is not None else pin.neutral(robot.model)
    robot.name = name
    return robot


def _load_rtb(spec: ArmSpec) -> Any:
    """The LBR iiwa 14 of rtb-data: its URDF says ``kuka_lbr_iiwa_support``, the folder is ``kuka_lbr_iiwa``."""
    pin = require("pinocchio", "pin", "the robot")
    rtbdata = require("rtbdata", "rtb-data", "the LBR iiwa 14 model")
    root = Path(rtbdata.__file__).parent
    urdfs = sorted(root.rglob(f"{spec.name}*.urdf"))
    if not urdfs:
        raise InputError(f"rtb-data has no {spec.name}.urdf under {root}: update it with `pip install -U rtb-data`")
    urdf = urdfs[0]
    text = urdf.read_text(encoding="utf-8").replace("package://kuka_lbr_iiwa_support/", "package://kuka_lbr_iiwa/")
    pkg_dir = next((p.parent for p in root.rglob("kuka_lbr_iiwa") if p.is_dir()), urdf.parents[2])
    model = pin.buildModelFromXML(text)
    visual = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.VISUAL, package_dirs=[str(pkg_dir)])
    collision = pin.buildGeomFromUrdfString(model, text, pin.GeometryType.COLLISION, package_dirs=[str(pkg_dir)])
    return pin.RobotWrapper(model, collision, visual)


def _add_brush(robot: Any, spec: ArmSpec, brush: BrushSpec) -> None:
    """Add the frame ``brush_tip`` and brush shapes (holder, handle, hair) on the mount frame."""
    pin = require("pinocchio", "pin", "the robot")
    coal = require("coal", "coal", "the robot")
    model = robot.model
    if not model.existFrame(spec.mount_frame):
        raise InputError(f"the robot has no frame {spec.mount_frame!r} to mount the brush on")
    fid = model.getFrameId(spec.mount_frame)
    mount = model.frames[fid]
    joint = mount.parentJoint
    if spec.mount_frame != "flange" and not model.existFrame("flange"):
        model.addFrame(pin.Frame("flange", joint, fid, mount.placement, pin.FrameType.OP_FRAME))
    tip = mount.placement * pin.SE3(np.eye(3), np.array([0.0, 0.0, spec.mount_offset + brush.length]))
    model.addFrame(pin.Frame("brush_tip", joint, fid, tip, pin.FrameType.OP_FRAME))
    robot.data = model.createData()

    z0 = spec.mount_offset
    handle = brush.length - brush.head_length
    parts = [
        ("brush_holder", coal.Cylinder(0.03, 0.025), z0 + 0.0125, KUKA_GREY),
        ("brush_handle", coal.Cylinder(brush.handle_radius, handle), z0 + handle / 2, (0.55, 0.33, 0.15, 1.0)),
        ("brush_hair", coal.Cone(brush.head_radius, brush.head_length), z0 + handle + brush.head_length / 2,
         (0.05, 0.05, 0.05, 1.0)),
    ]
    for gname, shape, zc, rgba in parts:
        placement = mount.placement * pin.SE3(np.eye(3), np.array([0.0, 0.0, zc]))
        for gm in (robot.visual_model, robot.collision_model):
            obj = pin.GeometryObject(gname, joint, fid, placement, shape)
            obj.meshColor = np.array(rgba)
            gm.addGeometryObject(obj)
    robot.visual_data = robot.visual_model.createData()
    robot.collision_data = robot.collision_model.createData()


# ---------------------------------------------------------------- the paper and the press calibration


@dataclass(frozen=True)
class Paper:
    """A sheet on the table in front of the robot, in the robot's base frame (m).

    The character's image (x right, y down) is laid on the sheet as seen from
    behind the robot: image x runs along ``-y`` of the base, image y (down)
    runs towards the robot (``-x``), turned by ``rotation_deg`` about z.

    Attributes
    ----------
    center : (x, y, z)
        Centre of the character box on the paper surface, m. The default
        (0.6 m in front of the base, on the table the arm stands on) is
        comfortably reachable by the LWR with the brush pointing down.
    size_mm : float
        Side of the square the image (or the strokes' bounding box) is scaled into.
    sheet_mm : (width, height)
        The paper sheet drawn in the viewer (A4 by default).
    rotation_deg : float
        Rotation of the character about the vertical.
    """

    center: tuple[float, float, float] = (0.6, 0.0, 0.0)
    size_mm: float = 120.0
    sheet_mm: tuple[float, float] = (210.0, 297.0)
    rotation_deg: float = 0.0

    def __post_init__(self) -> None:
        if len(self.center) != 3 or not np.all(np.isfinite(self.center)):
            raise InputError(f"Paper.center must be three finite numbers (m), got {self.center!r}")
        if not self.size_mm > 0:
            raise InputError(f"Paper.size_mm must be positive, got {self.size_mm!r}")

    @property
    def axes(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Unit vectors (in the base frame) of image x (right) and image y (down)."""
        c, s = np.cos(np.radians(self.rotation_deg)), np.sin(np.radians(self.rotation_deg))
        right = np.array([-s, -c, 0.0])
        down = np.array([-c, s, 0.0])
        return right, down

    def to_world(self, uv_mm: ArrayLike) -> NDArray[np.float64]:
        """Paper coordinates (mm from the centre, image axes) to base-frame points (m), shape (n, 3)."""
        uv = np.atleast_2d(np.asarray(uv_mm, dtype=float)) / 1000.0
        right, down = self.axes
        return np.asarray(self.center) + uv[:, :1] * right + uv[:, 1:2] * down

    def sheet_corners(self) -> NDArray[np.float64]:
        """The four corners of the sheet (m), shape (4, 3)."""
        w, h = self.sheet_mm
        return self.to_world([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])

    def moved(self, x: float, y: float | None = None) -> Paper:
        """The same paper with its centre at ``x`` (and ``y``)."""
        cx, cy, cz = self.center
        return Paper((float(x), cy if y is None else float(y), cz), self.size_mm, self.sheet_mm, self.rotation_deg)


@dataclass(frozen=True)
class PressCalibration:
    """Pressing depth from stroke width: a monotone (non-decreasing) piecewise-linear table.

    A round brush leaves a wider mark the deeper it is pressed; the table maps
    the ink width on paper (mm) to the depth of the tip below the paper
    surface (mm). Widths outside the table are clipped to its ends.
    """

    width_mm: tuple[float, ...] = (0.0, 1.0, 3.0, 6.0, 10.0, 16.0)
    depth_mm: tuple[float, ...] = (0.0, 0.0, 1.0, 2.5, 4.5, 7.0)

    def __post_init__(self) -> None:
        w, d = np.asarray(self.width_mm, float), np.asarray(self.depth_mm, float)
        if w.shape != d.shape or w.size < 2 or np.any(np.diff(w) <= 0) or np.any(np.diff(d) < 0):
            raise InputError("PressCalibration needs increasing widths and non-decreasing depths of equal length")

    def depth(self, width_mm: ArrayLike) -> NDArray[np.float64]:
        """Pressing depth (mm, >= 0) for ink widths (mm)."""
        return np.interp(np.asarray(width_mm, dtype=float), self.width_mm, self.depth_mm)


@dataclass(frozen=True)
class MotionParams:
    """Speeds and heights of the writing motion (m, s)."""

    writing_speed: float = 0.04  # m/s along a stroke on the paper
    travel_speed: float = 0.12  # m/s in the air
    lift_height: float = 0.03  # m above the paper between strokes
    rate_hz: float = 100.0  # waypoints per second (the controller rate)
    velocity_margin: float = 0.9  # use at most this share of each joint's speed limit


# ---------------------------------------------------------------- strokes to targets


@dataclass(frozen=True, eq=False)
class Targets:
    """Brush-tip targets along the whole writing motion.

    ``position (n, 3)`` in the base frame (m), ``contact (n,)`` brush on paper,
    ``stroke (n,)`` index of the stroke being written (or lifted from, or
    travelled to), ``point (n,)`` index of the stroke point (-1 in the air;
    the brush touches the paper while it presses in or lifts out), ``dt (n,)`` nominal time from the
    previous waypoint (s).
    """

    position: NDArray[np.float64]
    contact: NDArray[np.bool_]
    stroke: NDArray[np.int64]
    point: NDArray[np.int64]
    dt: NDArray[np.float64]
    px: NDArray[np.float64]  # (n, 2) the image point (NaN in the air)
    width_mm: NDArray[np.float64]  # (n,) ink width on the paper (0 in the air)


def _pixel_frame(strokes: list[Stroke], image_shape: tuple[int, int] | None) -> tuple[NDArray, float]:
    """Centre (px) and extent (px) of the box scaled into ``Paper.size_mm``."""
    if image_shape is not None:
        h, w = image_shape[:2]
        return np.array([(w - 1) / 2, (h - 1) / 2]), float(max(h, w))
    pts = np.vstack([s.points for s in strokes])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return (lo + hi) / 2, float(max(np.max(hi - lo), 1.0))


def _resample(path: NDArray[np.float64], speed: float, rate: float) -> tuple[NDArray, NDArray]:
    """Uniform-time samples along a polyline: returns (fractional point index (m,), dt (m,))."""
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    n = max(int(np.ceil(s[-1] / (speed / rate))), 1)
    si = np.linspace(0.0, s[-1], n + 1)
    idx = np.interp(si, s, np.arange(len(path), dtype=float)) if s[-1] > 0 else np.zeros(n + 1)
    dt = np.full(n + 1, s[-1] / speed / n if s[-1] > 0 else 1.0 / rate)
    return idx, dt


def writing_targets(
    strokes: list[Stroke],
    paper: Paper | None = None,
    *,
    image_shape: tuple[int, int] | None = None,
    press: PressCalibration | None = None,
    motion: MotionParams | None = None,
) -> Targets:
    """Stroke points (px) and widths to brush-tip targets, with the lifts in between.

    Each stroke is resampled at the controller rate for the writing speed;
    its points are mapped onto the paper (``Paper.to_world``) and pushed below
    the surface by the press depth of their width (``PressCalibration``). The
    brush starts above the first stroke, and between strokes it retreats
    straight up by ``lift_height``, travels in the air and approaches straight
    down.

    Raises
    ------
    InputError
        For no strokes, or a stroke with non-finite points or negative widths.
    """
    paper = paper or Paper()
    press = press or PressCalibration()
    motion = motion or MotionParams()
    strokes = list(strokes)
    if not strokes:
        raise InputError("no strokes to write: extract the strokes of a character first")
    for i, s in enumerate(strokes):
        if not isinstance(s, Stroke):
            raise InputError(f"stroke {i} is a {type(s).__name__}, not a callitools.strokes.Stroke")
        if not (np.all(np.isfinite(s.points)) and np.all(np.isfinite(s.widths))) or np.any(s.widths < 0):
            raise InputError(f"stroke {i} has non-finite points or negative widths: clean the stroke first")
    centre, extent = _pixel_frame(strokes, image_shape)
    mm_per_px = paper.size_mm / extent

    pos, contact, sid, pid, dts, pxs, wids = [], [], [], [], [], [], []

    def add(p, c, s, k, dt, px, w):
        pos.append(p)
        contact.append(c)
        sid.append(s)
        pid.append(k)
        dts.append(dt)
        pxs.append(px)
        wids.append(w)

    z_surface = paper.center[2]

    def air(a, b, s, k, px_k, w_k):
        """Straight line a -> b (a excluded) at the travel speed; below the surface the brush still
        touches the paper at stroke point k, its footprint shrinking as it rises (or growing as it lands)."""
        idx, dt = _resample(np.array([a, b]), motion.travel_speed, motion.rate_hz)
        pts = (a + (b - a) * idx[:, None])[1:]
        m = len(pts)
        bottom = min(a[2], b[2])
        touch = pts[:, 2] <= z_surface + 1e-12
        frac = np.clip((z_surface - pts[:, 2]) / (z_surface - bottom), 0, 1) if bottom < z_surface else touch * 1.0
        add(pts, touch, np.full(m, s), np.where(touch, k, -1), dt[1:],
            np.where(touch[:, None], px_k, np.nan), np.where(touch, w_k * frac, 0.0))

    last = None
    for i, s in enumerate(strokes):
        uv = (s.points - centre) * mm_per_px
        surface = paper.to_world(uv)
        if len(s) > 1:
            idx, dt = _resample(surface, motion.writing_speed, motion.rate_hz)
        else:
            idx, dt = np.zeros(1), np.full(1, 1.0 / motion.rate_hz)
        ar = np.arange(len(s), dtype=float)
        onpath = np.column_stack([np.interp(idx, ar, surface[:, j]) for j in range(3)])
        px = np.column_stack([np.interp(idx, ar, s.points[:, j]) for j in range(2)])
        w_mm = np.interp(idx, ar, s.widths) * mm_per_px
        onpath[:, 2] -= press.depth(w_mm) / 1000.0
        above_start = onpath[0].copy()
        above_start[2] = z_surface + motion.lift_height
        if last is None:
            add(above_start[None], np.zeros(1, bool), np.full(1, i), np.full(1, -1), np.full(1, 0.0),
                np.full((1, 2), np.nan), np.zeros(1))
        else:
            lifted = last[0].copy()
            lifted[2] = z_surface + motion.lift_height
            air(last[0], lifted, i - 1, *last[1:])  # retreat straight up
            air(lifted, above_start, i, -1, np.full(2, np.nan), 0.0)  # travel in the air
        air(above_start, onpath[0], i, 0, px[0], w_mm[0])  # approach: lands on the first point
        k = np.clip(np.round(idx[1:]).astype(int), 0, len(s) - 1)
        add(onpath[1:], np.ones(len(idx) - 1, bool), np.full(len(idx) - 1, i), k, dt[1:], px[1:], w_mm[1:])
        last = (onpath[-1], len(s) - 1, px[-1], w_mm[-1])
    lifted = last[0].copy()
    lifted[2] = z_surface + motion.lift_height
    air(last[0], lifted, len(strokes) - 1, *last[1:])
    return Targets(
        position=np.vstack(pos), contact=np.concatenate(contact), stroke=np.concatenate(sid).astype(np.int64),
        point=np.concatenate(pid).astype(np.int64), dt=np.concatenate(dts), px=np.vstack(pxs),
        width_mm=np.concatenate(wids),
    )


# ---------------------------------------------------------------- inverse kinematics


@dataclass(frozen=True)
class IKParams:
    """Damped-least-squares CLIK settings."""

    damping: float = 1e-4  # lambda^2 added to J J^T (m^2)
    tol_position: float = 1e-5  # m (0.01 mm)
    tol_axis: float = 1e-4  # rad, brush axis from vertical
    max_iter: int = 30  # per waypoint along the path
    max_iter_first: int = 300  # for the first waypoint, from the home posture
    max_step: float = 0.2  # rad per iteration (trust region)
    null_gain: float = 0.05  # step along the joint-limit avoidance gradient
    limit_margin: float = 1e-3  # rad kept from each limit


BRUSH_DOWN = np.array([0.0, 0.0, -1.0])


@dataclass
class _IKSolver:
    """CLIK on the ``brush_tip`` frame: 5-D task (3 position + 2 tilt), null space keeps joints centred."""

    robot: Any
    params: IKParams = field(default_factory=IKParams)

    def __post_init__(self) -> None:
        self.pin = require("pinocchio", "pin", "the robot")
        m = self.robot.model
        self.model = m
        self.data = m.createData()
        self.fid = m.getFrameId("brush_tip")
        lo, hi = m.lowerPositionLimit.copy(), m.upperPositionLimit.copy()
        finite = np.isfinite(lo) & np.isfinite(hi) & (hi - lo < 1e3)
        lo[~finite], hi[~finite] = -np.pi * 2, np.pi * 2
        self.lo, self.hi = lo + self.params.limit_margin, hi - self.params.limit_margin
        self.mid = (lo + hi) / 2
        self.range2 = ((hi - lo) / 2) ** 2
        self.rf = self.pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        if m.nq != m.nv:
            raise InputError(f"the robot has {m.nq} configuration and {m.nv} velocity variables: "
                             "only arms with revolute or prismatic joints are supported")

    def residual(self, q: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        """Tip position (3,), brush axis (3,), and the 5x nv task Jacobian at q."""
        J = self.pin.computeFrameJacobian(self.model, self.data, q, self.fid, self.rf)
        M = self.data.oMf[self.fid]
        return M.translation, M.rotation[:, 2], J

    def tip(self, q: NDArray) -> tuple[NDArray, NDArray]:
        self.pin.framesForwardKinematics(self.model, self.data, q)
        M = self.data.oMf[self.fid]
        return M.translation.copy(), M.rotation[:, 2].copy()

    def solve(self, target: NDArray, q: NDArray, max_iter: int) -> tuple[NDArray, float, float]:
        """Iterate from ``q`` towards ``target``; returns (q, position error m, axis error rad)."""
        p = self.params
        lam = p.damping
        nv = self.model.nv
        eye5 = np.eye(5)
        eye = np.eye(nv)
        perr = aerr = np.inf
        for _ in range(max_iter + 1):
            pos, z, J = self.residual(q)
            ep = target - pos
            eo = np.cross(z, BRUSH_DOWN)  # angular velocity turning the axis towards "down"
            perr = float(np.sqrt(ep @ ep))
            aerr = float(np.arccos(np.clip(-z[2], -1.0, 1.0)))
            if perr < p.tol_position and aerr < p.tol_axis:
                break
            Jt = np.vstack([J[:3], J[3:5]])  # rows: vx, vy, vz, wx, wy (world axes)
            e = np.concatenate([ep, eo[:2]])
            JJt = Jt @ Jt.T
            Jpinv = Jt.T @ np.linalg.solve(JJt + lam * eye5, eye5)
            grad = (q - self.mid) / self.range2  # joint-limit cost 1/2 sum ((q - mid) / half-range)^2
            dq = Jpinv @ e - p.null_gain * (eye - Jpinv @ Jt) @ grad
            step = np.max(np.abs(dq))
            if step > p.max_step:
                dq *= p.max_step / step
            q = np.clip(q + dq, self.lo, self.hi)
        return q, perr, aerr


def solve_ik(robot: Any, target: ArrayLike, q0: ArrayLike | None = None, *,
             params: IKParams | None = None) -> tuple[NDArray[np.float64], float, float]:
    """Joint angles putting ``brush_tip`` at ``target`` (m) with the brush pointing down.

    Returns ``(q, position error in m, axis error in rad)``; check the errors
    (the solver stops at ``max_iter_first`` iterations without raising).
    """
    params = params or IKParams()
    solver = _IKSolver(robot, params)
    q = np.asarray(robot.q0 if q0 is None else q0, dtype=float).copy()
    return solver.solve(np.asarray(target, dtype=float), q, params.max_iter_first)


# ---------------------------------------------------------------- the writing plan


@dataclass(frozen=True, eq=False)
class WritingPlan:
    """A joint trajectory that writes the character.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Time stamps (s), from 0.
    q : ndarray, shape (n, nq)
        Joint angles (rad).
    tip : ndarray, shape (n, 3)
        Achieved brush-tip positions (forward kinematics of ``q``), base frame, m.
    target : ndarray, shape (n, 3)
        Brush-tip targets.
    contact : ndarray of bool, shape (n,)
        Brush on the paper.
    stroke, point : ndarray of int, shape (n,)
        Stroke and stroke-point index of each waypoint (-1 in the air for ``point``).
    width_mm : ndarray, shape (n,)
        Ink width on the paper at each waypoint (0 in the air).
    joint_names : tuple of str
    robot_name : str
    paper : Paper
    """

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    tip: NDArray[np.float64]
    target: NDArray[np.float64]
    contact: NDArray[np.bool_]
    stroke: NDArray[np.int64]
    point: NDArray[np.int64]
    width_mm: NDArray[np.float64]
    joint_names: tuple[str, ...]
    robot_name: str
    paper: Paper
    velocity_limit: NDArray[np.float64]

    def __len__(self) -> int:
        return len(self.t)

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @property
    def tip_error(self) -> NDArray[np.float64]:
        """Distance between achieved and target tip positions (m), shape (n,)."""
        return np.linalg.norm(self.tip - self.target, axis=1)

    @property
    def joint_velocity(self) -> NDArray[np.float64]:
        """Finite-difference joint speeds between waypoints (rad/s), shape (n-1, nq)."""
        return np.diff(self.q, axis=0) / np.diff(self.t)[:, None]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict of the trajectory (what a robot controller needs)."""
        return {
            "robot": self.robot_name,
            "joint_names": list(self.joint_names),
            "units": {"t": "s", "q": "rad", "tip": "m"},
            "paper": {"center": list(self.paper.center), "size_mm": self.paper.size_mm,
                      "sheet_mm": list(self.paper.sheet_mm), "rotation_deg": self.paper.rotation_deg},
            "t": np.round(self.t, 6).tolist(),
            "q": np.round(self.q, 9).tolist(),
            "tip": np.round(self.tip, 9).tolist(),
            "target": np.round(self.target, 9).tolist(),
            "contact": self.contact.astype(bool).tolist(),
            "stroke": self.stroke.tolist(),
            "width_mm": np.round(self.width_mm, 4).tolist(),
        }

    def save(self, path: str | Path, *, force: bool = False) -> Path:
        """Write the joint trajectory with time stamps as CSV (``.csv``) or JSON (``.json``).

        The CSV has a header ``t,<joint names>,tip_x,tip_y,tip_z,contact,stroke``.
        Existing files are refused unless ``force``.
        """
        from ._io import check_new_file

        p = check_new_file(path, force=force)
        suffix = p.suffix.lower()
        if suffix == ".json":
            p.write_text(json.dumps(self.to_dict()) + "\n", encoding="utf-8")
        elif suffix == ".csv":
            header = ["t", *self.joint_names, "tip_x", "tip_y", "tip_z", "contact", "stroke"]
            table = np.column_stack([self.t, self.q, self.tip, self.contact.astype(float), self.stroke])
            fmt = ["%.6f"] + ["%.9f"] * (self.q.shape[1] + 3) + ["%d", "%d"]
            np.savetxt(p, table, delimiter=",", header=",".join(header), comments="", fmt=fmt)
        else:
            raise InputError(f"{p}: give a file name ending in .csv or .json")
        return p

    @classmethod
    def load_json(cls, path: str | Path) -> dict[str, Any]:
        """The dict written by ``save(".json")``."""
        return json.loads(Path(path).read_text(encoding="utf-8"))


def _joint_names(model: Any) -> tuple[str, ...]:
    return tuple(model.names[j] for j in range(1, model.njoints))


def _describe(targets: Targets, k: int) -> str:
    s = int(targets.stroke[k])
    if targets.contact[k]:
        x, y = targets.px[k]
        return f"stroke {s}, point {int(targets.point[k])} (x={x:.1f} px, y={y:.1f} px)"
    return f"the point in the air before or after stroke {s}"


def plan_writing(
    strokes: list[Stroke],
    robot: Any = None,
    paper: Paper | None = None,
    *,
    image_shape: tuple[int, int] | None = None,
    press: PressCalibration | None = None,
    motion: MotionParams | None = None,
    ik: IKParams | None = None,
    q_start: ArrayLike | None = None,
    suggest: bool = True,
) -> WritingPlan:
    """Plan the robot's joint trajectory that writes ``strokes`` on the paper.

    Parameters
    ----------
    strokes : list of Stroke
        Points ``(N, 2)`` in px (x right, y down) and widths ``(N,)`` in px.
    robot : RobotWrapper or str, optional
        A robot from :func:`load_robot`, or its name (default the KUKA LWR 4+).
    paper : Paper, optional
        Where the character goes (default :class:`Paper`).
    image_shape : (h, w), optional
        Scale the whole image into ``paper.size_mm`` (default: the strokes' box).
    press, motion, ik : optional
        Press calibration, speeds and heights, IK settings.
    q_start : array, optional
        Initial posture for the first IK solve (default ``robot.q0``).
    suggest : bool
        On an unreachable point, search for a paper placement that works and
        name it in the error.

    Returns
    -------
    WritingPlan

    Raises
    ------
    UnreachableError
        If a target cannot be reached within 0.1 mm with the brush pointing
        down: the message names the stroke and the point and suggests a
        ``Paper(center=...)`` that works.
    """
    if robot is None or isinstance(robot, str):
        robot = load_robot(robot or "kuka_lwr4")
    paper = paper or Paper()
    motion = motion or MotionParams()
    ik = ik or IKParams()
    targets = writing_targets(strokes, paper, image_shape=image_shape, press=press, motion=motion)
    solver = _IKSolver(robot, ik)
    n = len(targets.position)
    Q = np.empty((n, robot.model.nq))
    q = np.asarray(robot.q0 if q_start is None else q_start, dtype=float).copy()
    for k in range(n):
        q, perr, aerr = solver.solve(targets.position[k], q, ik.max_iter_first if k == 0 else ik.max_iter)
        if perr > 1e-4 or aerr > 1e-3:
            if k > 0:  # a jump on the path: try again from the home posture
                q2, perr2, aerr2 = solver.solve(targets.position[k], robot.q0.copy(), ik.max_iter_first)
                if perr2 < perr:
                    q, perr, aerr = q2, perr2, aerr2
            if perr > 1e-4 or aerr > 1e-3:
                where = _describe(targets, k)
                x, y, z = targets.position[k]
                hint = ""
                if suggest:
                    better = suggest_paper(robot, paper)
                    hint = (f"; try paper=Paper(center=({better.center[0]:.2f}, {better.center[1]:.2f}, "
                            f"{better.center[2]:.2f})) which this robot reaches" if better is not None
                            else "; no paper placement in front of this robot works: make the character smaller")
                raise UnreachableError(
                    f"{getattr(robot, 'name', 'the robot')} cannot reach {where} at "
                    f"({x:.3f}, {y:.3f}, {z:.3f}) m with the brush pointing down "
                    f"(missed by {perr * 1000:.2f} mm, {np.degrees(aerr):.2f} deg){hint}"
                )
        Q[k] = q
    # time stamps: the nominal step, stretched where a joint would exceed its speed limit
    vmax = np.asarray(robot.model.velocityLimit, dtype=float).copy()
    vmax[~np.isfinite(vmax) | (vmax <= 0)] = np.pi
    dq = np.abs(np.diff(Q, axis=0))
    need = np.max(dq / (motion.velocity_margin * vmax), axis=1)
    dt = np.maximum(targets.dt[1:], need)
    t = np.concatenate([[0.0], np.cumsum(dt)])
    tips = np.empty((n, 3))
    for k in range(n):
        tips[k] = solver.tip(Q[k])[0]
    return WritingPlan(
        t=t, q=Q, tip=tips, target=targets.position, contact=targets.contact, stroke=targets.stroke,
        point=targets.point, width_mm=targets.width_mm, joint_names=_joint_names(robot.model),
        robot_name=getattr(robot, "name", "robot"), paper=paper, velocity_limit=vmax,
    )


def reachable(robot: Any, points: ArrayLike, *, q0: ArrayLike | None = None,
              params: IKParams | None = None) -> NDArray[np.bool_]:
    """Which base-frame points the brush tip reaches pointing down (within 0.1 mm), shape (n,).

    Solves from ``q0`` (default ``robot.q0``) for the first point and warm-starts
    each next point from the last success, so order the points along a path.
    """
    params = params or IKParams()
    solver = _IKSolver(robot, params)
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    home = np.asarray(robot.q0 if q0 is None else q0, dtype=float)
    q = home.copy()
    ok = np.zeros(len(pts), bool)
    for i, p in enumerate(pts):
        q1, perr, aerr = solver.solve(p, q, 40)
        if not (perr < 1e-4 and aerr < 1e-3) and (i == 0 or ok[i - 1]):
            q1, perr, aerr = solver.solve(p, home.copy(), 120)
        ok[i] = perr < 1e-4 and aerr < 1e-3
        if ok[i]:
            q = q1
    return ok


def reachable_area(robot: Any, paper: Paper | None = None, *, extent_mm: float = 1000.0, step_mm: float = 50.0,
                   height: float = 0.0) -> tuple[NDArray, NDArray, NDArray[np.bool_]]:
    """Reachability of a grid on the paper plane (brush pointing down, ``height`` m above the paper).

    Returns ``(x (nx,), y (ny,), ok (ny, nx))`` in the base frame. The grid is
    swept in a serpentine so each IK solve starts from its neighbour.
    """
    paper = paper or Paper()
    xs = np.arange(0.0, extent_mm / 1000 + 1e-9, step_mm / 1000)
    ys = np.arange(-extent_mm / 2000, extent_mm / 2000 + 1e-9, step_mm / 1000)
    z = paper.center[2] + height
    ok = np.zeros((len(ys), len(xs)), bool)
    for j, y in enumerate(ys):
        order = range(len(xs)) if j % 2 == 0 else range(len(xs) - 1, -1, -1)
        pts = np.array([[xs[i], y, z] for i in order])
        ok[j, list(order)] = reachable(robot, pts)
    return xs, ys, ok


def suggest_paper(robot: Any, paper: Paper | None = None) -> Paper | None:
    """A paper placement (same size, moved along x, then y) whose character box this robot reaches.

    Checks the centre, the four corners of the character square and the lift
    height above them; returns None if no candidate works.
    """
    paper = paper or Paper()
    half = paper.size_mm / 2
    box = np.array([[0, 0], [-half, -half], [half, -half], [half, half], [-half, half]])
    lift = MotionParams().lift_height
    for y in (paper.center[1], 0.0):
        for x in (0.6, 0.5, 0.55, 0.45, 0.65, 0.4, 0.7, 0.35, 0.3, 0.75):
            cand = paper.moved(x, y)
            pts = cand.to_world(box)
            pts_up = pts + np.array([0.0, 0.0, lift])
            if np.all(reachable(robot, np.vstack([pts, pts_up]))):
                return cand
    return None


# ---------------------------------------------------------------- plots (matplotlib, imported lazily)


def arm_points(robot: Any, q: ArrayLike) -> NDArray[np.float64]:
    """Base, joint origins, flange and brush tip at ``q`` (the arm as a polyline), shape (m, 3)."""
    pin = require("pinocchio", "pin", "the robot")
    model = robot.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.asarray(q, dtype=float))
    pts = [np.zeros(3)] + [data.oMi[j].translation.copy() for j in range(1, model.njoints)]
    for name in ("flange", "brush_tip"):
        if model.existFrame(name):
            pts.append(data.oMf[model.getFrameId(name)].translation.copy())
    return np.array(pts)


def _paper_outline(ax: Any, paper: Paper, three_d: bool) -> None:
    c = paper.sheet_corners()
    c = np.vstack([c, c[:1]])
    if three_d:
        ax.plot(c[:, 0], c[:, 1], c[:, 2], color="0.4", lw=1)
    else:
        ax.plot(c[:, 0], c[:, 1], color="0.3", lw=1, label="paper sheet")


def plot_arm(robot: Any, q: ArrayLike, *, plan: WritingPlan | None = None, ax: Any = None) -> Any:
    """The arm as a 3-D polyline (joints as dots), the paper, and the tip path of ``plan``.

    Returns the 3-D axes.
    """
    from ._plot import get_ax

    ax = get_ax(ax, subplot_kw={"projection": "3d"})
    pts = arm_points(robot, q)
    ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], color="#ff6600", lw=5, solid_capstyle="round", label="arm")
    ax.scatter(pts[1:-2, 0], pts[1:-2, 1], pts[1:-2, 2], color="0.35", s=25, depthshade=False)
    ax.plot(pts[-2:, 0], pts[-2:, 1], pts[-2:, 2], color="#8b5a2b", lw=2, label="brush")
    paper = plan.paper if plan is not None else Paper()
    _paper_outline(ax, paper, True)
    if plan is not None:
        air = np.where(plan.contact, np.nan, 1.0)
        ink = np.where(plan.contact, 1.0, np.nan)
        ax.plot(*(plan.tip * air[:, None]).T, color="tab:blue", lw=0.8, ls="--", label="brush tip in the air")
        ax.plot(*(plan.tip * ink[:, None]).T, color="k", lw=1.2, label="brush tip on the paper")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    lim = 0.45
    ax.set_xlim(0.6 - lim - 0.3, 0.6 + lim - 0.3)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(0, 2 * lim)
    ax.set_box_aspect((1, 1, 1))
    return ax


def plot_reachable(xs: ArrayLike, ys: ArrayLike, ok: ArrayLike, paper: Paper | None = None, *,
                   ax: Any = None) -> Any:
    """Top view of :func:`reachable_area`: where the brush reaches the table pointing down."""
    from ._plot import get_ax

    ax = get_ax(ax)
    xs, ys, ok = np.asarray(xs), np.asarray(ys), np.asarray(ok, dtype=float)
    dx = xs[1] - xs[0] if len(xs) > 1 else 0.05
    dy = ys[1] - ys[0] if len(ys) > 1 else 0.05
    extent = (xs[0] - dx / 2, xs[-1] + dx / 2, ys[0] - dy / 2, ys[-1] + dy / 2)
    ax.imshow(ok, origin="lower", extent=extent, cmap="Greens", vmin=0, vmax=1.6, alpha=0.9, zorder=0)
    paper = paper or Paper()
    _paper_outline(ax, paper, False)
    half = paper.size_mm / 2
    box = paper.to_world([[-half, -half], [half, -half], [half, half], [-half, half], [-half, -half]])
    ax.plot(box[:, 0], box[:, 1], color="tab:red", lw=1.2, label="character box")
    ax.plot([0], [0], "ks", ms=8, label="robot base")
    ax.set_xlabel("x (m), in front of the robot")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    ax.legend(loc="upper left", fontsize=8)
    return ax
