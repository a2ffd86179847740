"""Build the MuJoCo model of robots and world with MjSpec, from validated robot files.

No robot XML exists anywhere: :func:`build_world` turns the ``robot:`` sections of the robots in
the world (:class:`sim.schema.RobotSection`) and the ``world:`` section into one ``MjSpec``, then
compiles it. Per robot instance every MuJoCo name is prefixed ``<instance>/`` so several robots
(of the same or different files) coexist; :class:`RobotLayout` records, per instance, the indices
the backend needs (qpos/dof addresses in the robot's joint order, actuator ids, sensor addresses).

Modelling choices:

- One shape per segment, mass at the shape's centre, inertia of a uniform solid of that shape
  (MuJoCo computes it from the geom). Good enough for 2.3 kg of servos and carbon plates.
- A joint sits at its segment's origin. Motor actuators (``gear 1``, torque clamp = stall
  torque) carry the servo torque that :mod:`sim.servo` computes; the motor's back-EMF is joint
  damping (stall torque / no-load speed), which MuJoCo integrates implicitly and which is what
  limits the speed; the gearbox adds armature (reflected rotor inertia) and friction loss.
- The robot is placed so that its lowest point touches the carpet at the zero pose. Self
  collisions: geoms of one robot that touch each other at the zero pose, and bodies at most three
  joints apart in the tree (the servo blocks of the 3-DOF hip around the pelvis hub, shoulder
  blocks and arms against the chest), are one compact servo assembly on the real robot and are
  excluded (otherwise the pelvis box stops the hip at ~37 deg of its 110 deg range); the legs
  collide with each other, the thighs with the chest, robots with robots.
- Model height and mass are checked against the robot file's stated totals (±2 %).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from sim.schema import RobotSection, expand_mirrors, joint_order
from sim.world import add_world
from sim.world_schema import PhysicsSection, RobotInstance, WorldSection


class ModelError(ValueError):
    """The robot file validates but the built model contradicts it (height, mass, names).

    ``path`` is the key path (in the composition) of the value the model contradicts."""

    def __init__(self, message: str, path: tuple[str | int, ...] = ("robot",)):
        super().__init__(message)
        self.path = path


@dataclass
class RobotLayout:
    """Where one robot instance lives inside the compiled model (filled after compile)."""

    instance: str
    section: RobotSection
    joint_names: tuple[str, ...]
    servo_types: tuple[str, ...]
    root_body: str
    qpos_adr: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    dof_adr: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    actuator_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    root_qpos_adr: int = 0
    root_dof_adr: int = 0
    root_body_id: int = 0
    body_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    foot_geom_ids: dict[str, int] = field(default_factory=dict)
    accel_adr: int = 0
    gyro_adr: int = 0
    imu_site_id: int = 0
    compass_body_id: int = 0
    camera_site_id: int = 0
    mass_kg: float = 0.0
    height_m: float = 0.0


def _zero_pose_extent(section: RobotSection) -> tuple[float, float, float]:
    """(lowest z, highest z, root z offset) of the robot at its zero pose, root at the origin.

    At the zero pose no joint is rotated, so a segment's world position is the sum of the
    ``pos`` chain; shapes are axis-aligned (capsules/cylinders along z).
    """
    segs, _ = expand_mirrors(section)
    origin: dict[str, np.ndarray] = {}

    def pos(name: str) -> np.ndarray:
        if name not in origin:
            s = segs[name]
            base = np.zeros(3) if s.parent is None else pos(s.parent)
            origin[name] = base + np.asarray(s.pos)
        return origin[name]

    lo, hi = math.inf, -math.inf
    for name, s in segs.items():
        c = pos(name) + np.asarray(s.geom_pos)
        half = {
            "box": s.size[-1] / 2,
            "capsule": s.size[-1] / 2 + s.size[0],
            "cylinder": s.size[-1] / 2,
            "sphere": s.size[0],
        }[s.shape]
        lo, hi = min(lo, c[2] - half), max(hi, c[2] + half)
    return lo, hi, -lo


def _add_robot(spec: mujoco.MjSpec, section: RobotSection, inst: RobotInstance) -> RobotLayout:
    segs, joints = expand_mirrors(section)
    p = f"{inst.name}/"
    lo, hi, root_z = _zero_pose_extent(section)
    height = hi - lo
    if abs(height - section.height) > 0.02 * section.height:
        raise ModelError(
            f"robot {section.name!r}: the built model is {height:.3f} m tall at the zero pose, "
            f"robot.height says {section.height:.3f} m (±2 %)", ("robot", "height"),
        )
    by_segment = {j.segment: (name, j) for name, j in joints.items()}
    children: dict[str | None, list[str]] = {}
    for name, s in segs.items():
        children.setdefault(s.parent, []).append(name)
    root = children[None][0]

    yaw = inst.yaw
    if inst.posture == "standing":
        quat = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
        z = root_z + 0.001
    else:
        # lying: pitched by +-90 deg about y, then yawed; dropped from just above the carpet.
        pitch = math.pi / 2 if inst.posture == "face_down" else -math.pi / 2
        qy = np.array([math.cos(pitch / 2), 0.0, math.sin(pitch / 2), 0.0])
        qz = np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])
        q = np.zeros(4)
        mujoco.mju_mulQuat(q, qz, qy)
        quat = q.tolist()
        depth = max(
            (s.size[0] / 2 if s.shape == "box" else s.size[0]) for s in segs.values()
        )
        z = depth + 0.01
    rgba = section.color

    def build(parent_body: mujoco.MjsBody, name: str, is_root: bool) -> None:
        s = segs[name]
        if is_root:
            zr = z + inst.lift if inst.fixed else z
            body = parent_body.add_body(name=p + name, pos=[inst.pos[0], inst.pos[1], zr],
                                        quat=quat)
            if not inst.fixed:
                body.add_freejoint(name=p + "root")
        else:
            body = parent_body.add_body(name=p + name, pos=s.pos)
        gtype = {
            "box": mujoco.mjtGeom.mjGEOM_BOX,
            "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
            "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
            "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
        }[s.shape]
        if s.shape == "box":
            size = [v / 2 for v in s.size]
        elif s.shape in ("capsule", "cylinder"):
            size = [s.size[0], s.size[1] / 2, 0.0]
        else:
            size = [s.size[0], 0.0, 0.0]
        color = s.color if s.color != [0.6, 0.6, 0.65, 1.0] else rgba
        body.add_geom(name=p + name, type=gtype, size=size, pos=s.geom_pos, mass=s.mass, rgba=color)
        if name in by_segment:
            jname, j = by_segment[name]
            servo = section.servo_types[j.servo]
            back_emf = servo.stall_torque / servo.no_load_speed
            body.add_joint(
                name=p + jname,
                type=mujoco.mjtJoint.mjJNT_HINGE,
                axis=j.axis,
                range=j.range,
                limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                damping=[back_emf, 0.0, 0.0],
                armature=servo.armature,
                frictionloss=servo.friction,
            )
        for child in children.get(name, []):
            build(body, child, False)

    build(spec.worldbody, root, True)

    sens = section.sensors
    body_of = {n: spec.body(p + n) for n in segs}
    body_of[sens.accelerometer.segment].add_site(name=p + "imu", pos=sens.accelerometer.pos)
    if sens.gyro.segment != sens.accelerometer.segment or sens.gyro.pos != sens.accelerometer.pos:
        body_of[sens.gyro.segment].add_site(name=p + "gyro_site", pos=sens.gyro.pos)
        gyro_site = p + "gyro_site"
    else:
        gyro_site = p + "imu"
    cam = sens.camera
    body_of[cam.segment].add_site(name=p + "camera", pos=cam.pos)
    # MuJoCo cameras look along their -z with +y up and +x to the right: in the segment frame
    # the view is (cos p, 0, sin p) (p = pitch, < 0 looks down), up (-sin p, 0, cos p), right -y.
    cp, sp = math.cos(cam.pitch), math.sin(cam.pitch)
    rot = np.array([[0.0, -sp, -cp], [-1.0, 0.0, 0.0], [0.0, cp, -sp]])  # columns x, y, z
    qc = np.zeros(4)
    mujoco.mju_mat2Quat(qc, rot.flatten())
    # MuJoCo stores only the vertical angle; the resolution's aspect carries the horizontal one
    # (tan(h/2) / tan(v/2) = width / height), so renderers and the Rerun frustum see 112 x 150 deg.
    height_px = 480
    width_px = max(2, round(height_px * math.tan(cam.fov[0] / 2) / math.tan(cam.fov[1] / 2)))
    body_of[cam.segment].add_camera(
        name=p + "camera", pos=cam.pos, quat=qc, fovy=math.degrees(cam.fov[1]),
        resolution=[width_px, height_px],
    )
    spec.add_sensor(
        name=p + "accelerometer", type=mujoco.mjtSensor.mjSENS_ACCELEROMETER,
        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=p + "imu",
    )
    spec.add_sensor(
        name=p + "gyro", type=mujoco.mjtSensor.mjSENS_GYRO,
        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=gyro_site,
    )

    order = joint_order(section)
    for jname in order:
        servo = section.servo_types[joints[jname].servo]
        spec.add_actuator(
            name=p + jname, trntype=mujoco.mjtTrn.mjTRN_JOINT, target=p + jname,
            gainprm=[1.0] + [0.0] * 9, biasprm=[0.0] * 10,
            forcelimited=mujoco.mjtLimited.mjLIMITED_TRUE,
            forcerange=[-servo.stall_torque, servo.stall_torque],
        )
    return RobotLayout(
        instance=inst.name, section=section, joint_names=order,
        servo_types=tuple(joints[j].servo for j in order), root_body=p + root,
        height_m=height,
    )


def _fill_layout(model: mujoco.MjModel, lay: RobotLayout) -> None:
    p = f"{lay.instance}/"
    jid = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, p + n) for n in lay.joint_names]
    lay.qpos_adr = np.array([model.jnt_qposadr[j] for j in jid], np.int64)
    lay.dof_adr = np.array([model.jnt_dofadr[j] for j in jid], np.int64)
    lay.actuator_ids = np.array(
        [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, p + n) for n in lay.joint_names],
        np.int64,
    )
    root_j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, p + "root")
    lay.root_qpos_adr = int(model.jnt_qposadr[root_j]) if root_j >= 0 else -1
    lay.root_dof_adr = int(model.jnt_dofadr[root_j]) if root_j >= 0 else -1
    lay.root_body_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, lay.root_body)
    lay.body_ids = np.array(
        [b for b in range(model.nbody) if (model.body(b).name or "").startswith(p)], np.int64
    )
    lay.mass_kg = float(model.body_subtreemass[lay.root_body_id])
    for side in ("left", "right"):
        gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{p}{side}_foot")
        if gid >= 0:
            lay.foot_geom_ids[side] = gid
    acc = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, p + "accelerometer")
    gyr = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, p + "gyro")
    lay.accel_adr = int(model.sensor_adr[acc])
    lay.gyro_adr = int(model.sensor_adr[gyr])
    lay.imu_site_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, p + "imu")
    lay.camera_site_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, p + "camera")
    lay.compass_body_id = mujoco.mj_name2id(
        model, mujoco.mjtObj.mjOBJ_BODY, p + lay.section.sensors.compass.segment
    )
    if abs(lay.mass_kg - lay.section.mass) > 0.02 * lay.section.mass:
        raise ModelError(
            f"robot {lay.section.name!r}: built model mass {lay.mass_kg:.3f} kg, "
            f"robot.mass says {lay.section.mass:.3f} kg (±2 %)", ("robot", "mass"),
        )


@dataclass
class BuiltWorld:
    """The compiled model plus where each robot sits in it."""

    model: mujoco.MjModel
    spec: mujoco.MjSpec
    robots: list[RobotLayout]
    world: WorldSection
    physics: PhysicsSection
    ball_body_id: int = -1
    ball_qpos_adr: int = -1
    ball_dof_adr: int = -1
    goal_centers: dict[str, np.ndarray] = field(default_factory=dict)


def build_world(
    robots: list[tuple[RobotSection, RobotInstance]],
    world: WorldSection,
    physics: PhysicsSection,
) -> BuiltWorld:
    """Compile one model holding the world and every robot instance."""
    names = [inst.name for _, inst in robots]
    if len(set(names)) != len(names):
        raise ModelError(f"robot instance names must be unique, found {names}",
                         ("world", "robots"))
    spec = mujoco.MjSpec()
    spec.modelname = "jupp_world"
    spec.compiler.degree = False
    spec.option.timestep = 1.0 / physics.rate
    spec.option.integrator = {
        "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
        "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
        "euler": mujoco.mjtIntegrator.mjINT_EULER,
        "rk4": mujoco.mjtIntegrator.mjINT_RK4,
    }[physics.integrator]
    spec.option.iterations = physics.solver_iterations
    spec.option.cone = (
        mujoco.mjtCone.mjCONE_ELLIPTIC
        if physics.cone == "elliptic"
        else mujoco.mjtCone.mjCONE_PYRAMIDAL
    )
    goal_centers = add_world(spec, world)
    # a robot of a team wears the team's colour (world.teams): who plays for whom shows in 3D
    team_rgba = {m.name: t.color for t in world.teams.values() for m in t.robots}
    layouts = [_add_robot(spec, section.model_copy(update={"color": team_rgba[inst.name]})
                          if inst.name in team_rgba else section, inst)
               for section, inst in robots]
    model = spec.compile()
    # Geoms of one robot that overlap at the initial pose are mechanically joined (a hip block
    # inside the pelvis): exclude those body pairs, recompile once.
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    pairs = set()
    for c in data.contact[: data.ncon]:
        b1, b2 = model.geom_bodyid[c.geom1], model.geom_bodyid[c.geom2]
        n1, n2 = model.body(b1).name, model.body(b2).name
        if n1 and n2 and n1.split("/")[0] == n2.split("/")[0] and "/" in n1 and "/" in n2:
            pairs.add((n1, n2))
    # Bodies at most three joints apart in the tree (the hip blocks and the chest
    # around the pelvis hub, the pelvis and the thigh across the three hip axes that meet in one
    # point) are one compact servo assembly on the robot: left to collide, the pelvis stops the
    # hip at ~37 deg of its 110 deg range and the chest hits the hip blocks when bending forward,
    # so squatting and getting up are impossible. The legs still collide with each other.
    def _ancestors(b: int) -> list[int]:
        out = [b]
        while b > 0:
            b = int(model.body_parentid[b])
            out.append(b)
        return out

    anc = {b: _ancestors(b) for b in range(1, model.nbody)}
    for b1 in range(1, model.nbody):
        for b2 in range(b1 + 1, model.nbody):
            n1, n2 = model.body(b1).name, model.body(b2).name
            if "/" not in n1 or n1.split("/")[0] != n2.split("/")[0] or "/" not in n2:
                continue
            common = next(a for a in anc[b1] if a in anc[b2])
            if anc[b1].index(common) + anc[b2].index(common) <= 3:
                pairs.add((n1, n2))
    if pairs:
        for n1, n2 in sorted(pairs):
            spec.add_exclude(bodyname1=n1, bodyname2=n2)
        model = spec.compile()
    for lay in layouts:
        _fill_layout(model, lay)
    built = BuiltWorld(model=model, spec=spec, robots=layouts, world=world, physics=physics,
                       goal_centers=goal_centers)
    if world.ball is not None:
        built.ball_body_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "ball")
        jid = model.body_jntadr[built.ball_body_id]
        built.ball_qpos_adr = int(model.jnt_qposadr[jid])
        built.ball_dof_adr = int(model.jnt_dofadr[jid])
    return built
