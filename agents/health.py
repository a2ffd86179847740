"""Validity and age of a sensor signal: the sensor agents' fault detection.

A sensor agent must not hold a failed reading in silence. :class:`SignalHealth` watches one
sampled signal (a vector, one validity) and :class:`RowsHealth` many at once (the joint group:
one validity per joint); both apply the same four tests to every delivered sample:

- **non-finite**: a NaN or inf component; invalid at once.
- **stale**: the sample's capture stamp (``SensorFrame.*_t_s``) is older than ``max_age_s``: the
  sensor stopped delivering (dropout) or delivers late (a latency spike). Detected once the age
  passes the bound, i.e. within ``max_age_s`` of the last good sample.
- **frozen**: bit-identical samples for longer than ``frozen_s``, while the stamps advance. A
  converter with noise never repeats a sample bit for bit over a window of many samples, so a
  repeat is a stuck sensor. Only a signal that has been seen to change is judged: a signal that is
  constant from the start (an ideal backend without noise) is not frozen, it is noiseless.
- **implausible step**: a component changes by more than ``max_step`` between two consecutive
  samples, faster than the body can move it (a bias switched on, a noise burst); invalid for
  ``step_hold_s`` after the last such step.

Each way of failing is logged once per episode (a warning naming the agent, the sensor, the
test and the simulated time), and once again when the signal is valid again. The checks are a
few scalar operations per sample: cheap enough for every sensor at its own rate.
"""

from __future__ import annotations

import math

import numpy as np

# the first samples after power-on (or t = 0 in simulation: the contacts settling) step
# legitimately; no step test before this time
SETTLE_S = 0.1
ROUGH_N = 9
REASONS = ("non-finite", "stale", "frozen", "implausible step", "blind")


class SignalHealth:
    """Validity and age of one vector signal (see module docstring)."""

    def __init__(self, agent, name: str, max_age_s: float, frozen_s: float, max_step: float,
                 step_hold_s: float = 0.5, max_roughness: float = math.inf):
        self.agent, self.name = agent, name
        self.max_age_s, self.frozen_s, self.max_step = max_age_s, frozen_s, max_step
        self.step_hold_s = step_hold_s
        self.max_roughness = max_roughness
        self.reset()

    def reset(self) -> None:
        self.prev: np.ndarray | None = None
        self.prev_stamp = math.nan
        self.prev_content = False
        self._d1: np.ndarray | None = None  # previous first difference
        self._rough = np.zeros(ROUGH_N)  # |second differences| of the last samples (ring)
        self._rough_i = 0
        self.changed_t = math.nan  # last time a sample differed from its predecessor
        self.step_t = -math.inf  # last implausible step
        self.valid = True
        self.age_s = 0.0
        self.reason = ""
        self._logged: set[str] = set()

    def update(self, t_s: float, stamp_s: float, value: np.ndarray, content: bool = True,
               fault: str = "") -> bool:
        """Judge the sample delivered at ``t_s`` (captured at ``stamp_s``); returns validity.

        ``content`` False: the sample carries nothing to compare (an image with no object in
        it), so a repeat is no sign of a frozen sensor. ``fault``: a failure the sensor itself
        reports (a blank image), the reason of invalidity. Samples without a stamp are not
        tested for steps (the first delivery replaces the initial zeros)."""
        age = t_s - stamp_s if stamp_s == stamp_s else 0.0
        self.age_s = age
        reason = fault
        finite = math.isfinite(float(np.sum(value)))
        if reason:
            pass
        elif not finite:
            reason = "non-finite"
        elif age > self.max_age_s:
            reason = "stale"
        new = stamp_s != self.prev_stamp or stamp_s != stamp_s
        if finite and new:
            prev = self.prev
            if prev is None:
                self.prev = np.array(value, float)
            else:
                if not content or not np.array_equal(prev, value):
                    if (content and self.prev_content and t_s >= SETTLE_S
                            and self.prev_stamp == self.prev_stamp
                            and bool(np.any(np.abs(value - prev) > self.max_step))):
                        self.step_t = t_s
                    self.changed_t = t_s
                if self.max_roughness < math.inf:
                    self._roughness(t_s, value - prev)
                prev[:] = value
            self.prev_content = content
            self.prev_stamp = stamp_s
        if not reason:
            if self.changed_t == self.changed_t and t_s - self.changed_t > self.frozen_s:
                reason = "frozen"
            elif t_s - self.step_t < self.step_hold_s:
                reason = "implausible step" if self.max_roughness == math.inf else "noisy"
        self._judge(t_s, reason)
        return self.valid

    def _roughness(self, t_s: float, d1: np.ndarray) -> None:
        """Noise-burst test: the median |second difference| of the last ROUGH_N samples."""
        if self._d1 is None:
            self._d1 = d1.copy()
            return
        self._rough[self._rough_i] = float(np.max(np.abs(d1 - self._d1)))
        self._rough_i = (self._rough_i + 1) % ROUGH_N
        self._d1[:] = d1
        if t_s >= SETTLE_S and float(np.median(self._rough)) > self.max_roughness:
            self.step_t = t_s

    def _judge(self, t_s: float, reason: str) -> None:
        if reason:
            if reason not in self._logged:
                self._logged.add(reason)
                self.agent.log("warning", f"sensor {self.name} invalid ({reason}) at "
                                          f"t = {t_s:.3f} s, age {self.age_s:.3f} s")
            self.valid, self.reason = False, reason
        elif not self.valid:
            self.valid, self.reason = True, ""
            if "recovered" not in self._logged:
                self._logged.add("recovered")
                self.agent.log("info", f"sensor {self.name} valid again at t = {t_s:.3f} s")


class RowsHealth:
    """Per-row validity of ``n`` signals sampled together (the joint group's joints).

    ``values`` of :meth:`update` is (k, n): k quantities per row (position, duty), judged
    together: a row is frozen when all its quantities repeat."""

    def __init__(self, agent, names: list[str], max_age_s: np.ndarray, frozen_s: np.ndarray,
                 max_step: np.ndarray, step_hold_s: float = 0.5):
        self.agent, self.names = agent, names
        self.max_age_s, self.frozen_s, self.max_step = max_age_s, frozen_s, max_step
        self.step_hold_s = step_hold_s
        n = len(names)
        self.valid = np.ones(n, dtype=bool)
        self.age_s = np.zeros(n)
        self._prev: np.ndarray | None = None
        self._prev_stamp = math.nan
        self._changed_t = np.full(n, math.nan)
        self._step_t = np.full(n, -math.inf)
        self._logged: set[tuple[int, str]] = set()
        self._bad = np.zeros(n, dtype=bool)

    def update(self, t_s: float, stamp_s: float, values: np.ndarray, pos: np.ndarray) -> None:
        """``values`` (k, n) as delivered; ``pos`` (n,) the position row (step test)."""
        age = t_s - stamp_s if stamp_s == stamp_s else 0.0
        self.age_s[:] = age
        finite = np.isfinite(values).all(axis=0)
        if (stamp_s != self._prev_stamp or stamp_s != stamp_s) and finite.any():
            prev = self._prev
            if prev is None:
                self._prev = values.copy()
            else:
                changed = (values != prev).any(axis=0) & finite
                self._changed_t[changed] = t_s
                with np.errstate(invalid="ignore"):
                    jump = np.abs(pos - prev[0]) > self.max_step
                if self._prev_stamp == self._prev_stamp and t_s >= SETTLE_S:
                    self._step_t[jump & finite & np.isfinite(prev[0])] = t_s
                np.copyto(prev, values, where=finite)
            self._prev_stamp = stamp_s
        with np.errstate(invalid="ignore"):
            frozen = t_s - self._changed_t > self.frozen_s  # NaN (never changed): False
        stepped = t_s - self._step_t < self.step_hold_s
        stale = age > self.max_age_s
        bad = ~finite | stale | frozen | stepped
        np.logical_not(bad, out=self.valid)
        if bad.any() or self._bad.any():
            for i in np.flatnonzero(bad != self._bad):
                if bad[i]:
                    reason = ("non-finite" if not finite[i] else "stale" if stale[i]
                              else "frozen" if frozen[i] else "implausible step")
                    key = (int(i), reason)
                    if key not in self._logged:
                        self._logged.add(key)
                        self.agent.log("warning", f"sensor pos_rad of joint {self.names[i]} "
                                                  f"invalid ({reason}) at t = {t_s:.3f} s, "
                                                  f"age {age:.3f} s")
            self._bad[:] = bad
