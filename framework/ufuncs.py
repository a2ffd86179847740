"""Numpy ufuncs for the per-tick hot paths, called directly.

``np.clip`` is a Python wrapper (argument dispatch, then ``ndarray.clip``, then the ufunc) that
costs about four times the ufunc itself on the small arrays of a robot (a few dozen joints);
``clip_ufunc(x, lo, hi, out=x)`` is the ufunc, and one call instead of ``np.minimum`` then
``np.maximum``. It computes ``min(max(x, lo), hi)``, so for ``lo <= hi`` it gives the bits of
either order of the two calls; NaN propagates.

``count_nonzero(x)`` is ``np.count_nonzero`` without its Python wrapper (a fifth of the cost):
the per-tick "is any flag set" test.
"""

from __future__ import annotations

try:
    from numpy._core.multiarray import count_nonzero
    from numpy._core.umath import clip as clip_ufunc
except ImportError:  # numpy < 2
    from numpy.core.multiarray import count_nonzero  # type: ignore[no-redef]
    from numpy.core.umath import clip as clip_ufunc  # type: ignore[no-redef]

__all__ = ["clip_ufunc", "count_nonzero"]
