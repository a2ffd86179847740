"""Ground truth of a simulated robot (``SensorFrame.truth``), for tests and analysis only.

:class:`Truth` is a dict of preallocated arrays that refreshes a key from the physics state when
it is read, so controllers (which must not read truth) pay nothing for it and tests, benchmarks
and the recorder always see current values. Keys: ``base_pos`` (pelvis origin, m),
``base_quat`` (w, x, y, z), ``base_rpy`` (rad; roll > 0 left side up, pitch > 0 nose down),
``base_vel`` (m/s), ``com`` (m), ``foot_force`` (N, normal force per foot, left/right; from the
contacts of each foot geom), ``ball_pos``, ``ball_vel``, ``joint_pos`` (exact joint angles).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from sim.model import BuiltWorld, RobotLayout


def quat_to_rpy(q: np.ndarray, out: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (rad, x-y-z intrinsic as z-y-x extrinsic) from a (w, x, y, z) quaternion."""
    w, x, y, z = q.tolist() if isinstance(q, np.ndarray) else q  # floats: cheaper than np scalars
    out[0] = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    out[1] = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    out[2] = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return out


class Truth(dict):
    """Ground truth of one robot, computed when a key is read (``frame.truth``).

    A dict of preallocated arrays; reading a key (``truth["base_pos"]``, ``.get``) refreshes that
    array from the physics state first, so a controller that never looks at the truth pays
    nothing for it, while tests and the recorder always see the current values. The arrays are
    updated in place: a kept reference shows the value of its last refresh.
    """

    def __init__(self, refresh: dict[str, Callable[[], None]]):
        super().__init__()
        self._refresh = refresh

    def __getitem__(self, key: str):
        fn = self._refresh.get(key)
        if fn is not None:
            fn()
        return super().__getitem__(key)

    def get(self, key: str, default=None):
        if key not in self:
            return default
        return self[key]

    def peek(self, key: str) -> np.ndarray:
        """The array as of its last refresh, without refreshing (keys refreshed together:
        ``base_pos``, ``base_quat``, ``base_rpy``, ``base_vel``; ``ball_pos``, ``ball_vel``)."""
        return super().__getitem__(key)

    def values(self):  # type: ignore[override]
        return [self[k] for k in self]

    def items(self):  # type: ignore[override]
        return [(k, self[k]) for k in self]




class TruthSource:
    """Fills one robot's :class:`Truth` from the MuJoCo data (one refresh function per key)."""

    def __init__(self, built: BuiltWorld, data: mujoco.MjData, layout: RobotLayout,
                 contacts: bool = True):
        self.built, self.data, self.layout = built, data, layout
        self.contacts = contacts
        self._force6 = np.zeros(6)
        refresh = {
            "base_pos": self._t_base, "base_quat": self._t_base, "base_rpy": self._t_base,
            "base_vel": self._t_base, "com": self._t_com, "joint_pos": self._t_joints,
            "ball_pos": self._t_ball, "ball_vel": self._t_ball, "foot_force": self._t_feet,
        }
        t = self.truth = Truth(refresh)
        for key, size in (("base_pos", 3), ("base_quat", 4), ("base_rpy", 3), ("base_vel", 3),
                          ("com", 3), ("foot_force", 2), ("ball_pos", 3), ("ball_vel", 3),
                          ("joint_pos", len(layout.joint_names))):
            dict.__setitem__(t, key, np.zeros(size))

    def _t_base(self) -> None:
        d, lay = self.data, self.layout
        t = self.truth
        get = dict.__getitem__
        get(t, "base_pos")[:] = d.xpos[lay.root_body_id]
        q = get(t, "base_quat")
        q[:] = d.xquat[lay.root_body_id]
        quat_to_rpy(q, get(t, "base_rpy"))
        if lay.root_dof_adr >= 0:
            get(t, "base_vel")[:] = d.qvel[lay.root_dof_adr:lay.root_dof_adr + 3]

    def _t_com(self) -> None:
        dict.__getitem__(self.truth, "com")[:] = self.data.subtree_com[
            self.layout.root_body_id]

    def _t_joints(self) -> None:
        self.data.qpos.take(self.layout.qpos_adr, out=dict.__getitem__(self.truth, "joint_pos"))

    def _t_ball(self) -> None:
        b, d, t = self.built, self.data, self.truth
        if b.ball_body_id >= 0:
            dict.__getitem__(t, "ball_pos")[:] = d.qpos[b.ball_qpos_adr:b.ball_qpos_adr + 3]
            dict.__getitem__(t, "ball_vel")[:] = d.qvel[b.ball_dof_adr:b.ball_dof_adr + 3]

    def _t_feet(self) -> None:
        d, lay = self.data, self.layout
        ff = dict.__getitem__(self.truth, "foot_force")
        ff[:] = 0.0
        ncon = d.ncon
        if not ncon or not self.contacts:
            return
        # one pass over the contacts in Python ints (a mask and flatnonzero per foot cost more
        # than the loop for the handful of contacts a standing or walking robot has); the sums
        # run in contact order as before, so the values are the same bits
        g1 = d.contact.geom1[:ncon].tolist()
        g2 = d.contact.geom2[:ncon].tolist()
        model, f6 = self.built.model, self._force6
        contact_force = mujoco.mj_contactForce
        for k, side in enumerate(("left", "right")):
            gid = lay.foot_geom_ids.get(side, -1)
            if gid < 0:
                continue
            total = 0.0
            for c in range(ncon):
                if g1[c] == gid or g2[c] == gid:
                    contact_force(model, d, c, f6)
                    total += f6[0]
            ff[k] = total
