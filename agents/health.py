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
from math import isfinite
from operator import sub

import numpy as np

from framework.ufuncs import count_nonzero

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
        self._rough_on = max_roughness < math.inf
        # no bound on any component (the imu): the step test can never fire, so it is skipped
        self._no_step = bool(np.all(np.asarray(max_step, float) == math.inf))
        self.reset()

    def reset(self) -> None:
        self.prev: list[float] | None = None
        self._steps: list[float] | None = None
        self.prev_stamp = math.nan
        self.prev_content = False
        self._d1: list[float] | None = None  # previous first difference
        self._rough = [0.0] * ROUGH_N  # |second differences| of the last samples (ring)
        self._rough_i = 0
        self._rough_over = ROUGH_N if self.max_roughness < 0.0 else 0  # ring entries above it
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
        tested for steps (the first delivery replaces the initial zeros).

        The vectors are short (2-3 components) and judged at 180 Hz, so the tests run on
        Python floats: a few microseconds instead of the tens that small-array numpy costs.
        A list ``value`` is taken as it is (Python floats, not copied: the caller's own)."""
        tv = type(value)
        v = (value.tolist() if tv is np.ndarray else value if tv is list  # type: ignore[assignment]
             else [float(x) for x in value])
        age = t_s - stamp_s if stamp_s == stamp_s else 0.0
        self.age_s = age
        finite = all(map(isfinite, v))
        reason = fault or ("non-finite" if not finite else
                           "stale" if age > self.max_age_s else "")
        if finite and (stamp_s != self.prev_stamp or stamp_s != stamp_s):  # a new sample
            prev = self.prev
            if prev is None:
                self.prev = v
            else:
                if not content or v != prev:
                    if (not self._no_step and content and self.prev_content
                            and t_s >= SETTLE_S and self.prev_stamp == self.prev_stamp):
                        steps = self._steps
                        if steps is None:  # the bound per component (a scalar broadcasts)
                            steps = self._steps = np.broadcast_to(
                                np.asarray(self.max_step, float), (len(v),)).tolist()
                        for a, b, m in zip(v, prev, steps, strict=True):
                            if abs(a - b) > m:
                                self.step_t = t_s
                                break
                    self.changed_t = t_s
                if self._rough_on:
                    self._roughness(t_s, list(map(sub, v, prev)))
                self.prev = v
            self.prev_content = content
            self.prev_stamp = stamp_s
        return self._verdict(t_s, reason)

    def update_xy(self, t_s: float, stamp_s: float, x: float, y: float,
                  content: bool = True) -> bool:
        """:meth:`update` of a two-component sample given as two Python floats (the imu's x
        and y axes, the compass's unit vector): the same tests in the same order, without the
        list building and ``map`` calls of the general form. The imu judges two samples per
        180 Hz tick; on the striker demo its sense took 12.6 us of CPU per tick with
        :meth:`update`, 9.4 with this form and its sensor arrays bound once (one run)."""
        age = t_s - stamp_s if stamp_s == stamp_s else 0.0
        self.age_s = age
        finite = isfinite(x) and isfinite(y)
        reason = "non-finite" if not finite else "stale" if age > self.max_age_s else ""
        if finite and (stamp_s != self.prev_stamp or stamp_s != stamp_s):  # a new sample
            prev = self.prev
            if prev is None:
                self.prev = [x, y]
            else:
                px, py = prev
                if not content or x != px or y != py:
                    if (not self._no_step and content and self.prev_content
                            and t_s >= SETTLE_S and self.prev_stamp == self.prev_stamp):
                        steps = self._steps
                        if steps is None:  # the bound per component (a scalar broadcasts)
                            steps = self._steps = np.broadcast_to(
                                np.asarray(self.max_step, float), (2,)).tolist()
                        if abs(x - px) > steps[0] or abs(y - py) > steps[1]:
                            self.step_t = t_s
                    self.changed_t = t_s
                if self._rough_on:  # _roughness, inlined
                    dx, dy = x - px, y - py
                    d1 = self._d1
                    if d1 is None:
                        self._d1 = [dx, dy]
                    else:
                        r = max(abs(dx - d1[0]), abs(dy - d1[1]))
                        i = self._rough_i
                        bound = self.max_roughness
                        self._rough_over += (r > bound) - (self._rough[i] > bound)
                        self._rough[i] = r
                        self._rough_i = i + 1 if i + 1 < ROUGH_N else 0
                        self._d1 = [dx, dy]
                        if t_s >= SETTLE_S and self._rough_over > ROUGH_N // 2:
                            self.step_t = t_s
                self.prev = [x, y]
            self.prev_content = content
            self.prev_stamp = stamp_s
        return self._verdict(t_s, reason)

    def _roughness(self, t_s: float, d1: list[float]) -> None:
        """Noise-burst test: the median |second difference| of the last ROUGH_N samples.

        ROUGH_N is odd, so the median (the middle of the sorted window, as numpy's) is above
        the bound exactly when more than half of the window is: a count kept per sample."""
        if self._d1 is None:
            self._d1 = d1
            return
        r = max(map(abs, map(sub, d1, self._d1)))
        i = self._rough_i
        bound = self.max_roughness
        self._rough_over += (r > bound) - (self._rough[i] > bound)
        self._rough[i] = r
        self._rough_i = i + 1 if i + 1 < ROUGH_N else 0
        self._d1 = d1
        if t_s >= SETTLE_S and self._rough_over > ROUGH_N // 2:
            self.step_t = t_s

    def _verdict(self, t_s: float, reason: str) -> bool:
        """After a sample (``update``, ``update_xy``): a frozen signal or one within the hold
        after an implausible step is a fault too; judge, and say whether the signal is valid."""
        if not reason:
            if self.changed_t == self.changed_t and t_s - self.changed_t > self.frozen_s:
                reason = "frozen"
            elif t_s - self.step_t < self.step_hold_s:
                reason = "implausible step" if not self._rough_on else "noisy"
        if reason or not self.valid:
            self._judge(t_s, reason)
        return self.valid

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

    ``values`` of :meth:`update` is (k, n): k quantities per row, judged together (a row is
    frozen when all its quantities repeat); row 0 is the one the step test watches (the
    joints' positions). ``valid`` and ``age_s`` are written in place: pass the agent's sensor
    arrays and they need no copy per tick."""

    def __init__(self, agent, names: list[str], max_age_s: np.ndarray, frozen_s: np.ndarray,
                 max_step: np.ndarray, step_hold_s: float = 0.5, *,
                 valid: np.ndarray | None = None, age_s: np.ndarray | None = None):
        self.agent, self.names = agent, names
        self.max_age_s, self.frozen_s, self.max_step = max_age_s, frozen_s, max_step
        self.step_hold_s = step_hold_s
        n = self.n = len(names)
        self.valid = valid if valid is not None else np.ones(n, dtype=bool)
        self.valid[...] = True
        self.age_s = age_s if age_s is not None else np.zeros(n)
        self.age_s[...] = 0.0
        self._age = 0.0  # the value age_s holds (filled only when it changes)
        self._prev: np.ndarray | None = None
        self._prev_stamp = math.nan
        self._changed_t = np.full(n, math.inf)  # never changed: never frozen
        self._oldest = math.inf  # min(_changed_t), kept when _changed_t changes
        self._step_t = np.full(n, -math.inf)
        self._last_step_t = -math.inf
        self._min_max_age = float(np.min(max_age_s)) if n else math.inf
        self._min_frozen = float(np.min(frozen_s)) if n else math.inf
        self._any_bad = False
        self._ones_n = np.ones(n)
        self._ones_k: np.ndarray | None = None  # one per quantity of a row, from the first sample
        self._ne: np.ndarray | None = None
        self._changed = np.zeros(n, dtype=bool)
        self._stepped = np.zeros(n, dtype=bool)
        self._all_rows = np.ones(n, dtype=bool)
        self._d = np.zeros(n)
        self._logged: set[tuple[int, str]] = set()
        self._bad = np.zeros(n, dtype=bool)
        self._src: np.ndarray | None = None  # the values array the flat views below belong to

    def _views(self, values: np.ndarray) -> None:
        """Flat views of ``values`` and of the previous sample, and a buffer of their size, so
        the common tick works on the whole (k, n) block with one call per operation."""
        self._src = values
        k = values.shape[0]
        flat = values.reshape(-1)
        self._flat = flat if np.shares_memory(flat, values) else None  # a copy would go stale
        self._prev_flat = self._prev.reshape(-1)  # type: ignore[union-attr]
        self._diff = np.zeros(k * self.n)
        self._diff_rows = self._diff.reshape(k, self.n)
        self._diff_row_list = list(self._diff_rows)  # row views, indexed without a new view
        self._ones_kn = np.ones(k * self.n)

    def update(self, t_s: float, stamp_s: float, values: np.ndarray) -> bool:
        """Judge ``values`` (k, n) as delivered at ``t_s`` (captured at ``stamp_s``); returns
        whether every value is finite.

        The common tick (a new sample, every value finite, no row bad or close to a bound) is a
        handful of whole-block calls on |values - previous| (zero exactly where a value
        repeats, its row 0 the step of the positions); the per-row verdicts run only when a
        scalar bound says that some row may fail (the oldest change near ``frozen_s``, a step,
        a stale stamp, a non-finite value, a row that was bad)."""
        age = t_s - stamp_s if stamp_s == stamp_s else 0.0
        if age != self._age:
            self.age_s.fill(age)
            self._age = age
        prev = self._prev
        if prev is not None and (stamp_s != self._prev_stamp or stamp_s != stamp_s):
            if values is not self._src:
                self._views(values)
            flat, d = self._flat, self._diff
            if flat is not None:
                np.subtract(flat, self._prev_flat, d)
                np.abs(d, d)
                # finite: both samples are (NaN and inf propagate; an overflow takes the
                # general path, which judges it)
                if math.isfinite(d.dot(self._ones_kn)):
                    return self._update_fast(t_s, stamp_s, age)
        return self._update_general(t_s, stamp_s, age, values)

    def _update_fast(self, t_s: float, stamp_s: float, age: float) -> bool:
        """A new sample, it and the previous one finite: the general path's first branch and
        verdict gate, on |values - previous| (``_diff``, computed by :meth:`update`)."""
        rows, changed, n = self._diff_row_list, self._changed, self.n
        # |diff| != 0: the value changed. A quantity that changed in every row (the joints'
        # noisy duty) says that every row changed without the or over the quantities (one
        # count instead of an or and a count: 1.2 us of the joint group's 180 Hz tick)
        if count_nonzero(rows[-1]) == n:
            n_changed = n
        else:
            if len(rows) == 2:
                np.logical_or(rows[0], rows[1], changed)
            else:
                np.logical_or.reduce(self._diff_rows, axis=0, out=changed)
            n_changed = count_nonzero(changed)
        if n_changed == n:
            self._changed_t.fill(t_s)
            self._oldest = t_s
        elif n_changed:
            np.copyto(self._changed_t, t_s, where=changed)
            self._oldest = float(self._changed_t.min())
        if self._prev_stamp == self._prev_stamp and t_s >= SETTLE_S:
            stepped = self._stepped
            np.greater(rows[0], self.max_step, stepped)  # rows[0] = |pos - previous pos|
            if count_nonzero(stepped):
                self._step_t[stepped] = t_s
                self._last_step_t = t_s
        self._prev_flat[...] = self._flat
        self._prev_stamp = stamp_s
        if not (self._any_bad or age > self._min_max_age
                or t_s - self._last_step_t < self.step_hold_s
                or t_s - self._oldest > self._min_frozen):
            return True  # every row valid, as the verdict would find
        self._verdict(t_s, age, self._all_rows)
        return True

    def _update_general(self, t_s: float, stamp_s: float, age: float,
                        values: np.ndarray) -> bool:
        """Every case: the first sample, non-finite values, no new sample (the reference
        semantics of :meth:`_update_fast`)."""
        if self._ones_k is None:
            self._ones_k = np.ones(values.shape[0])
            self._ne = np.zeros(values.shape, dtype=bool)
        all_finite = math.isfinite(values.dot(self._ones_n).dot(self._ones_k))
        new = stamp_s != self._prev_stamp or stamp_s != stamp_s
        prev = self._prev
        pos = values[0]
        if new and prev is not None and all_finite:
            ne = self._ne
            np.not_equal(values, prev, ne)
            np.logical_or.reduce(ne, axis=0, out=self._changed)
            np.copyto(self._changed_t, t_s, where=self._changed)
            self._oldest = float(self._changed_t.min())
            if self._prev_stamp == self._prev_stamp and t_s >= SETTLE_S:
                d = self._d
                np.subtract(pos, prev[0], d)
                np.abs(d, d)
                if (d > self.max_step).any():  # NaN in prev[0] compares False: no step
                    self._step_t[d > self.max_step] = t_s
                    self._last_step_t = t_s
            prev[...] = values
            self._prev_stamp = stamp_s
        elif new and (prev is None or not all_finite):
            finite = np.isfinite(values).all(axis=0)
            if finite.any():
                if prev is None:
                    self._prev = values.copy()
                else:
                    changed = (values != prev).any(axis=0) & finite
                    self._changed_t[changed] = t_s
                    self._oldest = float(self._changed_t.min())
                    jump = np.abs(pos - prev[0]) > self.max_step
                    if self._prev_stamp == self._prev_stamp and t_s >= SETTLE_S:
                        hit = jump & finite & np.isfinite(prev[0])
                        if hit.any():
                            self._step_t[hit] = t_s
                            self._last_step_t = t_s
                    np.copyto(prev, values, where=finite)
                self._prev_stamp = stamp_s
        if all_finite and not (self._any_bad or age > self._min_max_age
                               or t_s - self._last_step_t < self.step_hold_s
                               or t_s - self._oldest > self._min_frozen):
            return True  # every row valid, as the general verdict below would find
        self._verdict(t_s, age, np.isfinite(values).all(axis=0))
        return all_finite

    def _verdict(self, t_s: float, age: float, finite: np.ndarray) -> None:
        """Per-row validity and the once-per-episode log lines."""
        frozen = t_s - self._changed_t > self.frozen_s  # +inf (never changed): False
        stepped = t_s - self._step_t < self.step_hold_s
        stale = age > self.max_age_s
        bad = ~finite | stale | frozen | stepped
        np.logical_not(bad, self.valid)
        self._any_bad = bool(bad.any())
        if self._any_bad or self._bad.any():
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
            self._bad[...] = bad
