"""The 3D world in Rerun, built from the compiled MuJoCo model.

Why from the ``MjModel`` and not from the robot YAML: the model is what the physics simulates, so
the viewer shows exactly the links, collision shapes, ball, field and goals that MuJoCo moves; a
second description could silently drift from it. The only MuJoCo-specific code of the recording
lives here, the framework recorder (``framework/recording``) calls this through the small
``WorldLog`` protocol (``log_static``, ``record``, ``flush``) and never imports mujoco.

Entity layout (all under ``world/``, the 3D view's origin):

- ``world/bodies/<body>``            time-varying ``Transform3D``: world pose (``xpos``, ``xquat``);
  bodies welded to the world (goals) get one static pose
- ``world/bodies/<body>/<geom>``     static shape, with a static transform from body to geom frame
- ``world/bodies/<body>/<camera>``   static transform and ``Pinhole``: the camera's field of view
  (a frustum drawn by the viewer; MuJoCo cameras look along -Z with +Y up, Rerun's ``RUB``)
- ``world/static/<geom>``            geoms of the world body (field plane, goals): static only
- ``world/follow/<robot>``           time-varying translation: the point on the ground under the
  robot's root body, not rotating. The blueprint's 3D views use it as their *origin*, so the eye
  stays behind-left of the robot wherever it walks (Rerun 0.41's ``tracking_entity`` did not move
  an eye the blueprint places: measured in headless Chromium); one per robot, so a team
  recording can give each robot a view of its own (``follow_paths``).
- robots are coloured by body part (:mod:`sim.rerun_world_colours`, ``core_rgb`` per robot)

Cost: poses are not logged one call per body per tick. ``record`` copies ``xpos`` and ``xquat``
of all bodies into one preallocated block (numpy, no allocation); ``flush`` sends each body's
column with one ``send_columns`` when the block is full or the run ends. MuJoCo quaternions are
(w, x, y, z), Rerun's are (x, y, z, w): the reorder happens once per flush on the whole block.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import mujoco
import numpy as np
import rerun as rr

from framework.recording.buffers import changed_rows
from sim.rerun_world_colours import geom_colours

TIMELINE = "sim_time"  # same name as framework.recording.paths.TIMELINE (duration, ns)
WORLD = "world"

# Unnamed MuJoCo objects get stable names from their index so paths are deterministic.
_GEOM = mujoco.mjtObj.mjOBJ_GEOM
_BODY = mujoco.mjtObj.mjOBJ_BODY
_CAM = mujoco.mjtObj.mjOBJ_CAMERA

# A plane with size 0 is infinite in MuJoCo; the viewer needs a finite patch (chosen: 10 m).
_INFINITE_PLANE_HALF_M = 5.0
# Where the camera frustum's far plane is drawn (chosen: 8 cm; Jupp's 150 deg wide-angle lens
# spreads it to about +-30 cm there, enough to see without covering the field).
_FRUSTUM_DISTANCE_M = 0.08


def _name(model: mujoco.MjModel, obj: mujoco.mjtObj, i: int, prefix: str) -> str:
    """An entity path part for a MuJoCo object.

    Robot instances prefix their names (``jupp/left_foot``); the slash becomes a dot
    (``jupp.left_foot``) rather than a nested path, because body entities carry *world* poses
    and must never be nested in another body's entity (Rerun composes nested transforms).
    """
    name = mujoco.mj_id2name(model, obj, i)
    return rr.escape_entity_path_part(name.replace("/", ".")) if name else f"{prefix}{i}"


def _rgba_u8(rgba: np.ndarray) -> list[int]:
    return [round(float(c) * 255) for c in np.clip(rgba, 0.0, 1.0)]


def _xyzw(wxyz: np.ndarray) -> list[float]:
    return [float(wxyz[1]), float(wxyz[2]), float(wxyz[3]), float(wxyz[0])]


def geom_archetype(model: mujoco.MjModel, g: int, color: list[int] | None = None
                   ) -> rr.AsComponents | None:
    """The Rerun shape of geom ``g`` in its own frame (``None`` for types not drawn), in the
    model's colour unless ``color`` (RGBA 0-255) is given."""
    kind = model.geom_type[g]
    size = model.geom_size[g]
    color = _rgba_u8(model.geom_rgba[g]) if color is None else color
    T = mujoco.mjtGeom
    if kind == T.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[size], colors=[color], fill_mode="solid")
    if kind == T.mjGEOM_SPHERE:
        return rr.Ellipsoids3D(half_sizes=[[size[0]] * 3], colors=[color], fill_mode="solid")
    if kind == T.mjGEOM_ELLIPSOID:
        return rr.Ellipsoids3D(half_sizes=[size], colors=[color], fill_mode="solid")
    if kind == T.mjGEOM_CAPSULE:
        # MuJoCo: centred, half-length size[1] along z; Rerun: from 0 to length along +z.
        return rr.Capsules3D(
            lengths=[2 * size[1]], radii=[size[0]], translations=[[0, 0, -size[1]]],
            colors=[color],
        )
    if kind == T.mjGEOM_CYLINDER:
        return rr.Cylinders3D(
            lengths=[2 * size[1]], radii=[size[0]], centers=[[0, 0, 0]], colors=[color],
            fill_mode="solid",
        )
    if kind == T.mjGEOM_PLANE:
        hx = size[0] if size[0] > 0 else _INFINITE_PLANE_HALF_M
        hy = size[1] if size[1] > 0 else _INFINITE_PLANE_HALF_M
        return rr.Boxes3D(half_sizes=[[hx, hy, 0.0005]], colors=[color], fill_mode="solid")
    if kind == T.mjGEOM_MESH:
        m = model.geom_dataid[g]
        v0, nv = model.mesh_vertadr[m], model.mesh_vertnum[m]
        f0, nf = model.mesh_faceadr[m], model.mesh_facenum[m]
        return rr.Mesh3D(
            vertex_positions=model.mesh_vert[v0 : v0 + nv],
            triangle_indices=model.mesh_face[f0 : f0 + nf],
            albedo_factor=color,
        )
    return None


class MujocoWorldLog:
    """Logs a MuJoCo model's bodies, geoms and cameras to a Rerun recording.

    ``record(t_ns)`` is called by the recorder on the instants its detail level samples the world
    (it reads ``data.xpos``/``data.xquat``, so call it after the backend advanced to ``t``);
    ``flush()`` sends the buffered poses. ``capacity`` rows are buffered before an automatic flush.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        *,
        capacity: int = 2048,
        frustum_distance_m: float = _FRUSTUM_DISTANCE_M,
        core_rgb: Mapping[str, tuple[int, int, int]] | None = None,
    ) -> None:
        self.model = model
        self.data = data
        # robots coloured by body part, the core per robot (the team hook: sim/rerun_world_colours)
        self.geom_rgba = geom_colours(model, core_rgb)
        self.frustum_distance_m = float(frustum_distance_m)
        # Bodies that can move get a pose per sample: those with a joint between them and the
        # world (``body_weldid != 0``) and mocap bodies. Bodies welded to the world (goals) get
        # one static pose in ``log_static``.
        moving = [
            b for b in range(1, model.nbody)
            if model.body_weldid[b] != 0 or model.body_mocapid[b] >= 0
        ]
        self.moving = np.array(moving, dtype=np.int64)
        self.static_bodies = [b for b in range(1, model.nbody) if b not in set(moving)]
        # contiguous ids (the normal case: robots and the ball after the static world) copy
        # as a slice view; otherwise np.take into the preallocated row
        self._slice = (
            slice(moving[0], moving[-1] + 1)
            if moving and moving == list(range(moving[0], moving[-1] + 1)) else None
        )
        self.body_paths = [f"{WORLD}/bodies/{_name(model, _BODY, b, 'body')}" for b in moving]
        self._follow(model)
        nb = len(moving)
        self._t_ns = np.empty(capacity, dtype=np.int64)
        self._pos = np.empty((capacity, nb, 3))
        self._quat = np.empty((capacity, nb, 4))
        self._n = 0
        self._rec: rr.RecordingStream | None = None
        # set by the recorder from its detail level: leave out a body's poses that equal both
        # neighbours *as stored* (float32, Rerun's transform datatype), e.g. a ball at rest,
        # whose float64 pose still jitters by 1e-14 m
        self.drop_repeats = False

    def _follow(self, model: mujoco.MjModel) -> None:
        """A follow frame per robot (every free-moving subtree of more than one body; the
        ball is one) and ``focus_path``, the largest robot's, which the 3D views use as their
        origin."""
        sizes = np.zeros(model.nbody, dtype=np.int64)
        for b in range(model.nbody - 1, 0, -1):  # children have larger ids than parents
            sizes[b] += 1
            sizes[model.body_parentid[b]] += sizes[b]
        roots = [b for b in range(1, model.nbody)
                 if model.body_parentid[b] == 0 and model.body_weldid[b] != 0 and sizes[b] > 1]
        moving = {int(b): j for j, b in enumerate(self.moving)}
        self.follow_paths: dict[str, str] = {}
        self._follow_cols: list[tuple[str, int]] = []
        for b in roots:
            name = mujoco.mj_id2name(model, _BODY, b) or f"body{b}"
            robot = name.split("/", 1)[0]
            path = f"{WORLD}/follow/{rr.escape_entity_path_part(robot)}"
            self.follow_paths[robot] = path
            self._follow_cols.append((path, moving[b]))
        best = max(roots, key=lambda b: (sizes[b], -b), default=None)
        self.focus_path = None if best is None else self._follow_cols[roots.index(best)][0]

    # -- protocol used by framework.recording.Recorder -------------------------------------

    def log_static(self, rec: rr.RecordingStream) -> None:
        """Once, before t = 0: shapes, their body-relative frames, cameras, the world geoms."""
        self._rec = rec
        m = self.model
        rec.log(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        if self.static_bodies:
            # a private MjData: the logger never touches the simulation's state
            d = mujoco.MjData(m)
            mujoco.mj_kinematics(m, d)
            for b in self.static_bodies:
                rec.log(
                    f"{WORLD}/bodies/{_name(m, _BODY, b, 'body')}",
                    rr.Transform3D(translation=d.xpos[b],
                                   quaternion=rr.Quaternion(xyzw=_xyzw(d.xquat[b]))),
                    static=True,
                )
        for g in range(m.ngeom):
            shape = geom_archetype(m, g, self.geom_rgba.get(g))
            if shape is None:
                continue
            b = int(m.geom_bodyid[g])
            gname = _name(m, _GEOM, g, "geom")
            if b == 0:
                path = f"{WORLD}/static/{gname}"
            else:
                path = f"{WORLD}/bodies/{_name(m, _BODY, b, 'body')}/{gname}"
            rec.log(
                path,
                rr.Transform3D(
                    translation=m.geom_pos[g], quaternion=rr.Quaternion(xyzw=_xyzw(m.geom_quat[g]))
                ),
                shape,
                static=True,
            )
        for c in range(m.ncam):
            b = int(m.cam_bodyid[c])
            parent = f"{WORLD}/static" if b == 0 else f"{WORLD}/bodies/{_name(m, _BODY, b, 'body')}"
            w, h = (int(x) for x in m.cam_resolution[c])
            if w <= 1 or h <= 1:  # MuJoCo's default 1x1: draw a 4:3 frustum (chosen)
                w, h = 640, 480
            rec.log(
                f"{parent}/{_name(m, _CAM, c, 'camera')}",
                rr.Transform3D(
                    translation=m.cam_pos[c], quaternion=rr.Quaternion(xyzw=_xyzw(m.cam_quat[c]))
                ),
                rr.Pinhole(
                    # MuJoCo's fovy is the full vertical angle in degrees
                    focal_length=(h / 2) / math.tan(math.radians(float(m.cam_fovy[c])) / 2),
                    width=w,
                    height=h,
                    camera_xyz=rr.ViewCoordinates.RUB,
                    image_plane_distance=self.frustum_distance_m,
                ),
                static=True,
            )

    def record(self, t_ns: int) -> None:
        """Buffer the world pose of every body at simulated time ``t_ns`` (no allocation)."""
        i = self._n
        self._t_ns[i] = t_ns
        if self._slice is not None:
            self._pos[i] = self.data.xpos[self._slice]  # a view: copies in place
            self._quat[i] = self.data.xquat[self._slice]
        else:
            np.take(self.data.xpos, self.moving, axis=0, out=self._pos[i])
            np.take(self.data.xquat, self.moving, axis=0, out=self._quat[i])
        self._n = i + 1
        if self._n == len(self._t_ns):
            self.flush()

    def flush(self) -> None:
        """Send the buffered poses: one ``send_columns`` per body for the whole block."""
        n = self._n
        if n == 0 or self._rec is None:
            self._n = 0
            return
        times = [rr.TimeColumn(TIMELINE, duration=self._t_ns[:n].astype("timedelta64[ns]"))]
        xyzw = self._quat[:n][:, :, [1, 2, 3, 0]]
        if self.drop_repeats and n > 2:
            pose32 = np.concatenate([self._pos[:n], xyzw], axis=2).astype(np.float32)
        for j, path in enumerate(self.body_paths):
            pos, quat, index = self._pos[:n, j], xyzw[:, j], times
            if self.drop_repeats and n > 2:
                keep = changed_rows(pose32[:, j])
                if not keep.all():
                    pos, quat = pos[keep], quat[keep]
                    index = [rr.TimeColumn(TIMELINE, duration=self._t_ns[:n][keep]
                                           .astype("timedelta64[ns]"))]
            self._rec.send_columns(
                path, indexes=index,
                columns=rr.Transform3D.columns(translation=pos, quaternion=quat),
            )
        for path, j in self._follow_cols:
            ground = self._pos[:n, j].copy()
            ground[:, 2] = 0.0  # on the carpet under the robot, never tilted with it
            self._rec.send_columns(path, indexes=times,
                                   columns=rr.Transform3D.columns(translation=ground))
        self._n = 0
