"""The body-part layer: what the trunk and the limbs run at 83.3 Hz.

gait_equations.py (eqs (3)-(28) of the paper), gait_engine.py (central clock, command ramp,
fade-in; the one place where REP-103 commands become the paper's a_Robot), attitude_feedback.py
(the gait's postural responses to the trunk's attitude), gait.py (the trunk's
``gait`` and the limb followers ``leg_gait``/``arm_gait``), limbs.py (which trunk child is the
left leg: the ``legs``/``arms`` params), stand.py, motions/ (keyframe kicks and get-ups),
gait_config.py and gait_plot.py (the gait constants of a robot file, ``jupp plot gait``).
"""

from behaviors.body import gait, stand  # noqa: F401  (registration side effects)
from behaviors.body.motions import whole_body  # noqa: F401  (kicks, get-ups)
