# Jupp, the 60 cm KidSize humanoid of S. Behnke, "Online Trajectory Generation for Omnidirectional
# Biped Walking", ICRA 2006 ("paper" below). Every physical value has a unit and a source:
#   paper      - stated in the paper (section III/IV)
#   datasheet  - manufacturer's figure for the named part (as recalled where marked; not in the paper)
#   chosen     - our choice, with the reason
# The simulator (sim/) builds the MuJoCo model from this file with MjSpec; there is no robot XML.
#
# Frame and conventions (joint zero pose = straight legs and arms hanging, the paper's zero of
# eqs (1)-(2)): x forward, y left, z up. Axes are given for the left side; `mirror: true` makes the
# right twin by reflecting in the sagittal plane (an axis (x, y, z) becomes (-x, y, -z)), so on both
# sides: leg/hip roll > 0 moves the leg outward, hip pitch > 0 moves the leg in front of the trunk,
# thigh yaw > 0 turns the toe outward, knee < 0 bends the knee (theta_Knee = -2 acos(eta)), ankle
# pitch > 0 lifts the toe, ankle roll > 0 lifts the outer edge of the foot; the hip roll, hip pitch
# and thigh yaw axes meet in one point, and the ankle pitch and roll axes in another.

robot:
  name: jupp
  kind: humanoid
  height: 60 cm             # paper
  mass: 2.3 kg              # paper (the segment masses below sum to it)
  # hip-to-ankle length l of eq (3), thigh = shank (paper). chosen (walking): the gait's
  # stance leg sweeps 2 a_p in 1.5 steps, so one step covers (4/3) l sin(a_p); the measured
  # 9.14 cm at a_p = 0.25 then gives l = 0.277 m, and 2.41 cm at a_r = 0.0625 gives 0.29 m.
  # 28 cm also gives human-like proportions (hip at 53 % of the height). Was 37 cm (from eq (3)
  # alone), which walked 30 % too fast.
  leg_length: 28 cm
  color: [0.22, 0.22, 0.26, 1.0]

  servo_types:
    S9152:                  # Futaba S9152: hip roll and pitch, knees, ankles, trunk
      stall_torque: 200 Ncm   # paper
      mass: 85 g              # paper
      no_load_speed: 0.20 s/60deg  # datasheet (Futaba S9152 at 6 V), as recalled
      control_rate: 300 Hz    # paper: "about 300 Hz for the digital servos"
      full_duty_error: 3 deg  # chosen: digital servos drive full duty a few degrees off target
      derivative_time: 2 ms   # chosen: a little D on the potentiometer rate
      deadband: 0.1 deg       # chosen: ~1 us of pulse width, typical digital servo dead band
      backlash: 0.3 deg       # chosen: small; the paper's extra ball bearings stiffen the hinges
      armature: 2.0e-3 kgm2   # chosen: rotor ~5e-8 kgm2 reflected through a ~200:1 gearbox
      friction: 3 Ncm         # chosen: gear friction, 1.5 % of stall torque
    DS8811:                 # Graupner DS 8811: hip yaw (thigh) joints
      stall_torque: 190 Ncm   # paper
      mass: 66 g              # paper
      no_load_speed: 0.12 s/60deg  # datasheet (DS 8811), as recalled
      control_rate: 300 Hz    # chosen: a digital servo like the S9152
      full_duty_error: 3 deg  # chosen: as S9152
      derivative_time: 2 ms   # chosen: as S9152
      deadband: 0.1 deg       # chosen: as S9152
      backlash: 0.3 deg       # chosen: as S9152
      armature: 1.5e-3 kgm2   # chosen: smaller, faster gearbox than the S9152
      friction: 3 Ncm         # chosen: as S9152
    SES640:                 # arms: shoulders and elbows
      stall_torque: 64 Ncm    # paper
      mass: 28 g              # paper
      no_load_speed: 0.14 s/60deg  # chosen: typical for this class; no datasheet at hand
      control_rate: 300 Hz    # chosen: treated as digital, one control rate for all servos
      full_duty_error: 4 deg  # chosen: a softer small servo
      derivative_time: 2 ms   # chosen: as S9152
      deadband: 0.2 deg       # chosen: a cheaper servo's wider dead band
      backlash: 0.5 deg       # chosen: small servo gears have more play
      armature: 4.0e-4 kgm2   # chosen: small motor, ~150:1 gearbox
      friction: 1 Ncm         # chosen: 1.5 % of stall torque

  # Segments: one shape each (box: x y z extents; capsule/cylinder: radius, length along z),
  # `pos` = the segment's origin (its joint) in the parent's frame at the zero pose, `geom_pos` =
  # the shape's centre in the segment frame; the mass sits at the shape's centre. Masses are
  # chosen so that servo masses (paper) sit where the servos are and the total is 2.3 kg; the upper
  # body is kept low and light (chosen: walking stability). Sizes and positions
  # are chosen unless a line says otherwise: they give the paper's 60 cm, thigh = shank, and
  # servo-sized blocks where the paper puts servos. The builder checks the model's height and mass
  # against robot.height and robot.mass (±2 %).
  segments:
    pelvis:                 # root; its origin is the hip point height, between the hips
      parent: null
      pos: 0 0 0 m
      shape: box
      size: 7 18 5 cm       # chosen: spans the 14 cm hip spacing
      geom_pos: 0 0 2 cm
      mass: 250 g           # chosen: two hip roll servos (2 x 85 g, paper) + pelvis plate
    left_hip_block:         # between hip roll and hip pitch: the hip pitch servo
      parent: pelvis
      pos: 0 7 0 cm         # chosen (walking): hip spacing 14 cm; with a_Shift = 0.12 rad on
                            # a 28 cm leg the trunk then sways over the stance foot's centre
                            # (10 cm spacing fell sideways within 2 s)
      shape: box
      size: 5 4 5 cm
      geom_pos: 0 0 -1 cm
      mass: 100 g           # paper: S9152 85 g, + bracket (chosen)
      mirror: true
    left_upper_thigh:       # between hip pitch and thigh yaw: the thigh yaw servo
      parent: left_hip_block
      pos: 0 0 0 m          # the three hip axes meet in one point
      shape: box
      size: 4 4.5 4 cm
      geom_pos: 0 0 -4 cm
      mass: 80 g            # paper: DS 8811 66 g, + bracket (chosen)
      mirror: true
    left_thigh:             # below the thigh yaw joint, down to the knee
      parent: left_upper_thigh
      pos: 0 0 0 m
      shape: capsule
      size: 2 4 cm          # radius, length
      geom_pos: 0 0 -10 cm
      mass: 120 g           # paper: knee S9152 85 g, + carbon (chosen)
      mirror: true
    left_shank:             # knee to ankle
      parent: left_thigh
      pos: 0 0 -14 cm       # thigh = shank = leg_length / 2 (paper: equal lengths)
      shape: capsule
      size: 2 8 cm
      geom_pos: 0 0 -7 cm
      mass: 170 g           # paper: ankle pitch S9152 85 g + microcontroller board in the shank
      mirror: true
    left_ankle_block:       # between ankle pitch and ankle roll: the ankle roll servo
      parent: left_shank
      pos: 0 0 -14 cm
      shape: box
      size: 4 4 3 cm
      geom_pos: 0 0 0 m
      mass: 90 g            # paper: S9152 85 g, + bracket (chosen)
      mirror: true
    left_foot:              # carbon composite foot plate (paper)
      parent: left_ankle_block
      pos: 0 0 0 m
      shape: box
      size: 14 10 1.2 cm    # chosen: long enough for 9 cm steps; 10 cm wide (walking: 7.5 cm
                            # tipped over the outer edge at the end of the sway, 9 cm fell in 3 of
                            # 8 runs forward + sideways + turning), gap between the feet 5 cm
      geom_pos: 2 0.5 -2.9 cm   # sole 3.5 cm below the ankle axis, 2 cm more toe than heel
      mass: 60 g            # chosen
      mirror: true
    trunk:                  # chest above the trunk joint: Pocket PC 170 g (paper), battery, boards
      parent: pelvis
      pos: 0 0 4.5 cm
      shape: box
      size: 8 15 17 cm      # chosen: taller chest keeps the 60 cm with the 28 cm legs
      geom_pos: 0 0 8.5 cm
      mass: 470 g           # chosen: makes 2.3 kg in total
    head:                   # lightweight foam (paper), with the compass module
      parent: trunk
      pos: 0 0 17 cm
      shape: box
      size: 7 7 7 cm        # chosen: head top at 60 cm (paper height)
      geom_pos: 0 0 3.5 cm
      mass: 60 g            # chosen
    left_shoulder:          # between shoulder pitch and roll: the shoulder roll servo
      parent: trunk
      pos: 0 9 15.5 cm      # chosen: shoulders 1.5 cm below the top of the chest
      shape: box
      size: 3 2 3 cm
      geom_pos: 0 1 0 cm
      mass: 30 g            # paper: SES640 28 g
      mirror: true
    left_upper_arm:
      parent: left_shoulder
      pos: 0 1 0 cm
      shape: capsule
      size: 1.5 7 cm
      geom_pos: 0 0 -5.5 cm
      mass: 70 g            # paper: elbow SES640 28 g, + tube (chosen)
      mirror: true
    left_forearm:           # carbon composite sheet (paper)
      parent: left_upper_arm
      pos: 0 0 -11 cm
      shape: capsule
      size: 1.2 8 cm
      geom_pos: 0 0 -5.5 cm
      mass: 40 g            # chosen
      mirror: true

  # 19 joints (paper: 6 per leg, 3 per arm, 1 in the trunk). Ranges chosen: wide enough for
  # walking, kicking and getting up (knee to -150 deg), within what the brackets allow.
  joints:
    left_thigh_yaw:   {segment: left_thigh,       axis: [0, 0, 1],  range: -30 45 deg,  servo: DS8811, mirror: true}
    left_hip_roll:    {segment: left_hip_block,   axis: [1, 0, 0],  range: -25 60 deg,  servo: S9152,  mirror: true}
    left_hip_pitch:   {segment: left_upper_thigh, axis: [0, -1, 0], range: -45 110 deg, servo: S9152,  mirror: true}
    left_knee:        {segment: left_shank,       axis: [0, -1, 0], range: -150 2 deg,  servo: S9152,  mirror: true}
    left_ankle_pitch: {segment: left_ankle_block, axis: [0, -1, 0], range: -70 70 deg,  servo: S9152,  mirror: true}
    left_ankle_roll:  {segment: left_foot,        axis: [1, 0, 0],  range: -35 35 deg,  servo: S9152,  mirror: true}
    # arms: shoulder pitch > 0 = arm in front of the trunk, roll > 0 = outward, elbow > 0 = forearm forward
    left_shoulder_pitch: {segment: left_shoulder,  axis: [0, -1, 0], range: -180 180 deg, servo: SES640, mirror: true}
    left_shoulder_roll:  {segment: left_upper_arm, axis: [1, 0, 0],  range: -10 150 deg,  servo: SES640, mirror: true}
    left_elbow:          {segment: left_forearm,   axis: [0, -1, 0], range: -5 150 deg,   servo: SES640, mirror: true}
    # trunk pitch > 0 = the chest leans forward
    trunk_pitch:         {segment: trunk,          axis: [0, 1, 0],  range: -30 90 deg,   servo: S9152}

  stand_pose: {}            # all zero: straight legs, arms hanging (the gait's gamma = 0 pose)

  sensors:
    joints:                 # potentiometers read by the HCS12 boards (paper)
      rate: 180 Hz          # paper: the boards' 180 Hz cycle
      latency: 6 ms         # chosen: one board cycle (rounded to 5 physics steps)
      noise: 0.2 deg        # chosen
      resolution: 0.3 deg   # chosen: 10-bit A/D over the potentiometer's travel
      range: 180 deg        # chosen: potentiometer travel +-180 deg; readings saturate beyond
      duty_noise: 0.05      # chosen: duty estimated from the signal's fine structure (paper)
    accelerometer:          # ADXL203, dual axis, +-1.5 g (paper)
      segment: trunk
      pos: 0 0 4 cm
      axes: [x, y]
      range: 1.5 g0         # paper
      noise: 0.02 m/s2      # chosen: datasheet noise density over ~50 Hz bandwidth, rounded up
      rate: 180 Hz          # chosen: sampled in the board cycle
      latency: 6 ms         # chosen
    gyro:                   # ADXRS150 (+-150 deg/s) and ADXRS300 (+-300 deg/s) (paper)
      segment: trunk
      pos: 0 0 4 cm
      axes: [x, y]          # chosen: roll rate on the 150, pitch rate (falls) on the 300
      range: 150 300 300 deg/s  # paper: x 150, y 300; z: no such gyro on Jupp (model value)
      noise: 0.005 rad/s    # chosen: datasheet-like rate noise
      rate: 180 Hz          # chosen
      latency: 6 ms         # chosen
    compass:                # compass module in the head, PWM output (paper)
      segment: head
      rate: 15 Hz           # chosen: PWM frame of a hobby compass module, ~65 ms
      latency: 70 ms        # chosen: one PWM frame plus decoding
      noise: 2 deg          # chosen
    camera:                 # Fly-CAM CF 1.3M with ultra-wide-angle lens at the larynx (paper)
      segment: trunk
      pos: 4.5 0 15 cm      # paper: at the position of the larynx (front of the chest, top)
      pitch: -15 deg        # chosen: tilted down so feet and horizon are both in view
      # paper: about 112 x 150 deg. chosen: 112 horizontal, 150 vertical (portrait), which is what
      # lets it see its own feet and objects above the horizon at the same time
      fov: 112 150 deg
      rate: 25 Hz           # chosen: frame rate of vision on the 520 MHz Pocket PC
      latency: 80 ms        # chosen: capture plus vision
      angle_noise: 2 deg    # chosen
      distance_noise: 10 %  # chosen: distance from the image position of a wide-angle lens
      max_distance: 5 m     # chosen: the ball is a few pixels beyond that
      detection_probability: 0.95  # chosen


# The default agent hierarchy (framework/): robot (41.7 Hz) -> trunk (83.3 Hz, the
# central clock of the gait) -> legs, arms (83.3 Hz) -> joint agents (180 Hz, the HCS12 boards'
# cycle, paper IV), plus the sensor agents. Rates: paper ("every 12 ms", "180 Hz"); the robot
# layer at half the body-part rate is chosen. Joint agents take their limits from the robot
# section above (ranges, servo no-load speeds).
agents:
  jupp:
    kind: robot
    period_s: 0.024               # chosen: 41.7 Hz, every second body-part tick
    sensors:
      # the trunk's fused attitude (roll > 0 left side up, pitch > 0 nose down; agents/attitude.py)
      attitude_rad: {aggregate: last, source: trunk.attitude_rad}
      attitude_valid: {aggregate: last, dtype: bool, source: trunk.attitude_valid}
      # the camera's horizon: the second, independent measurement of the trunk's tilt
      horizon_rad: {aggregate: last, source: camera.horizon_rad}
      horizon_seen: {aggregate: last, dtype: bool, source: camera.horizon_seen}
      camera_valid: {aggregate: last, dtype: bool, source: camera.valid}
      # 0 upright, 1 face down, 2 face up: tilt of the trunk's attitude, with hysteresis
      # (behaviors/robot/perception.py fall_state); the soccer layer's get_up reads it too. While the
      # attitude is invalid (the imu failed: agents/health.py) the tilt comes from the camera's
      # horizon, and a valid camera that lost the horizon looks at the floor or the ceiling
      fallen:
        aggregate: fall_state
        source: [trunk.attitude_rad, trunk.attitude_valid, camera.horizon_rad,
                 camera.horizon_seen, camera.valid]
    behaviors:
      # a fall is logged once and stops the gait (the trunk's stand takes over) while fallen
      fall_guard: {type: fall_guard}
      # a lasting disagreement of the imu's attitude with the camera's horizon is logged once
      attitude_monitor: {type: attitude_monitor}
    children:
      compass: {kind: compass, rate_hz: 15}     # the compass module's rate (robot.sensors)
      camera: {kind: camera, rate_hz: 25}       # the camera's frame rate (robot.sensors)
      trunk:
        kind: trunk
        period_s: 0.012           # paper: targets every 12 ms
        sensors:
          # the robot's one tilt sensor: the imu's fused attitude and its rate, latest sample
          attitude_rad: {aggregate: last, source: imu.attitude_rad}
          attitude_rate_rad_s: {aggregate: last, source: imu.attitude_rate_rad_s}
          # False while neither the accelerometer nor the gyros pass their checks
          attitude_valid: {aggregate: last, dtype: bool, source: imu.valid}
        behaviors:
          # The omnidirectional gait engine (behaviors/body/gait.py): the central clock runs in the
          # trunk (paper V-B) and configures the limbs below. Every constant of eqs (3)-(28)
          # under the paper's names; values are the paper's unless marked.
          gait:
            type: gait
            params:
              psi: 1.573             # steps/s (paper, VI)
              # leg_length_m: l of eq (3); unset = robot.leg_length (28 cm)
              a_shift_0: 0.12        # eq (5): a_Shift = 0.12 + 0.08 |(a_r, a_p)| + 0.7 |a_r|
              a_shift_speed: 0.08
              a_shift_lateral: 0.7
              foot_shift: -0.5       # eq (7)
              v_short: 3.0           # eq (8)
              o_short: -0.05
              a_short_0: 0.2         # a_Short = 0.2 + 2 |(a_r, a_p)|
              a_short_speed: 2.0
              c_foot_short: 0.125    # theta_FootShort; printed 1.25 (docs/paper-notes.md 6)
              v_load: 3.0            # eq (9)
              a_load_0: 0.025        # eq (10)
              a_load_speed: 0.5
              v_swing: 2.0           # eq (12)
              o_swing: -0.15
              foot_swing_r: 0.25     # eq (17)
              foot_swing_p: 0.25     # eq (18)
              foot_bal_r: 0.5        # eq (19)
              foot_bal_r_phase: 0.35
              foot_bal_p_0: 0.02     # eqs (20)-(21)
              foot_bal_p_speed: 0.08
              foot_bal_p_osc: 0.04
              foot_bal_p_phase: 0.7
              leg_bal_r_0: 0.01      # eq (22)
              leg_bal_r_lateral: 1.0
              leg_bal_r_turn: 0.1
              # chosen: the feasible envelope of a_Robot (rad), well inside what `jupp bench walk`
              # sustains for 20 s (5 bisection steps; --quick's 2 steps give coarse lower bounds):
              # alone a_r 0.131, a_p 0.525 / -0.544, a_y 0.775 (the search cap, no fall); combined
              # fwd+right 0.112 each, fwd+turn 0.281, all three 0.131 (right+turn 0.15 each:
              # turning spreads the legs by eq (22), which helps sideways walking), because
              # transitions and combinations are harder; combinations are limited by the diamond
              # |a_r|/a_r_max + |a_p|/a_p_max (a_p_min) + |a_y|/a_y_max <= 1 (600 s of random
              # commands inside it: no fall)
              a_r_max: 0.09
              a_p_max: 0.28
              a_p_min: -0.34
              a_y_max: 0.6
              # chosen: the arms swing with the contralateral leg (paper V-C, no equations given)
              arm_swing: 1.0
              arm_roll_0: 0.15
              arm_extension_0: -0.3
              trunk_pitch_0: 0.0
              # chosen: command ramp (rad of a_Robot per s) and fade-in from standing (s)
              ramp_r: 0.1
              ramp_p: 0.25
              ramp_y: 0.4
              fade_s: 1.0
              # departures from the printed equations to undo, by name (docs/paper-notes.md;
              # `jupp bench walk --evidence`): none, the robot walks with the corrected forms
              printed: []
              # attitude feedback (behaviors/body/attitude_feedback.py; `jupp bench push` runs
              # it on and off side by side, `jupp bench walk --feedback on` walks with it).
              # chosen: off, because no gain set measured so far is better than open loop in
              # every (gait, direction) row of `jupp bench push` (docs/results.md, Pushes).
              # The step, posture and slowing gains below are the best of 40 CMA-ES candidates
              # (python -m benchmarks.push_tune: 5 generations of 8, pushes of 1.25 and 2 times
              # the open-loop threshold of every walking row, seed 31; score 0.56 against open
              # loop's 0.35, on the held-out seed 32 0.31 against 0.29). On the bench's seeds
              # (11, 12), walking forward, they survive more than open loop pushed from behind
              # (0.875 against 0.5 N s), toward 225 and 315 deg, but less toward 90, 135, 180
              # and 270 deg (0.125 against 0.5 N s at 135); walking sideways more in 6 of 8
              # directions, less at 0 deg. And they hurt the walk (`jupp bench walk --feedback
              # on`): 4 of the 13 rows fall once in 60 s (backward, fwd+right, fwd+left,
              # back+right), sideways right runs at x1.24 of the paper, and the 1800 s of
              # abrupt transitions fall 4 times (0 open loop). The gains before (step_p 1.0,
              # step_p_d 0.1, the others 0) were equal or worse in every push row
              feedback:
                enabled: false
                ref_bins: 32          # 1: 2.5 ticks per bin at psi 1.573, the sway is smooth
                ref_weight: 0.1       # 1 per visit: the reference settles in ~4 cycles (5 s)
                deadband_rad: 0.03    # rad: the learned cycle's scatter is 0.02 rad (p95)
                deadband_rad_s: 0.4   # rad/s: the rate's scatter (gyro noise 0.005 is far below)
                hip_p: 0.1252         # rad/rad (tuned); 1.0 (with hip_p_d 0.1) survived 0.38 N s
                                      # from behind instead of 0.63, and with ankle_p 1.0 (the
                                      # stand's gains) the walk fell without a push
                hip_p_d: 0.0156       # rad/(rad/s) (tuned)
                ankle_p: 0.0012       # rad/rad (tuned: the search drove it to 0)
                ankle_p_d: 0.1998     # rad/(rad/s) (tuned)
                hip_r: 0.9266         # rad/rad (tuned): the trunk rolled against a sideways tilt
                hip_r_d: 0.0          # rad/(rad/s): not searched
                ankle_r: 0.6004       # rad/rad (tuned)
                ankle_r_d: 0.0        # rad/(rad/s): not searched
                max_posture_rad: 0.3  # rad: well inside the hip and ankle ranges
                step_p: 0.0052        # rad of swing-leg pitch per rad of pitch error (tuned: the
                                      # search drove it to 0; 2-3 fell to 0.13 N s pushes)
                step_p_d: 0.1951      # rad per rad/s of pitch rate (tuned): the lunge follows
                                      # the rate, a capture step, not the tilt
                step_r: 0.4294        # rad of swing-leg roll per rad of roll error (tuned)
                step_r_d: 0.0007      # rad per rad/s (tuned: ~0)
                max_step_p: 0.1116    # rad (tuned): 3 cm of a 28 cm leg
                max_step_r: 0.0367    # rad (tuned): keeps the feet from crossing (5 cm gap)
                swing_gamma: 0.25     # 1: the swing leg's shortening at a_p 0.25 reaches 0.7,
                                      # the stance leg's loading stays below 0.05
                lunge_tau_s: 0.05     # s: four ticks, the servos' own lag
                lunge_decay_s: 0.5    # s: a landed leg keeps its offset for about one step
                widen: 0.6782         # rad/rad (tuned): feet apart while the trunk rolls
                slow_tilt_rad: 0.15   # rad: twice the walk's own largest tilt error
                slow_rate_rad_s: 1.0  # rad/s of mean |rate error|: a push, not the sway
                osc_tau_s: 0.5        # s: about one step (0.64 s)
                slow_gain: 2.193      # 1 per unit (tuned)
                slow_min: 0.3         # 1: down to 30 % of the command, near stepping in place
                slow_recover_per_s: 0.5  # 1/s: back to the full command in 2 s
              # which children are the left and right limbs (the equations compute them in
              # that order; the limbs carry no side): rows of leg_command / arm_command
              legs: {left: left_leg, right: right_leg}
              arms: {left: left_arm, right: right_arm}
          # holds the pose while the robot layer's gait_enable is False: the default (the robot
          # stands until a skill walks) and while fallen
          stand:
            type: stand
            inhibits: [gait]
            params:
              # the ankle and hip strategy while standing (behaviors/body/stand.py), measured
              # with `jupp bench push` (standing rows, seeds 11, 12): 1.6-2 times the open-loop
              # impulse toward the front and the back, the same sideways (1.5 N s; roll terms
              # changed nothing there, a sideways push needs a step). Off with the gait's
              # feedback: the bench switches both
              feedback:
                enabled: false
                ref_bins: 1           # 1: standing has no cycle, the reference is one attitude
                ref_weight: 0.01      # 1 per tick (12 ms): the standing attitude in ~1.2 s
                deadband_rad: 0.005   # rad: standing still scatters by < 0.002 rad
                deadband_rad_s: 0.05  # rad/s: ten times the gyro noise
                ankle_p: 1.0          # rad of foot pitch per rad of pitch error: presses the
                                      # toe (heel) the robot tips over; alone it survived 1.0 N s
                                      # from behind (open loop 0.5) but fell to 0.25 from the
                                      # front; 2.0 (or ankle_p_d 0.2) oscillates at ~7 Hz
                ankle_p_d: 0.1        # rad per rad/s
                hip_p: 1.0            # rad of trunk counter-rotation per rad of pitch error:
                                      # with it, pushes from the front are survived too (0.375
                                      # to 0.75 N s on seed 12, where ankle alone fell)
                hip_p_d: 0.1          # rad per rad/s
        children:
          # gyro_range_rps: robot.sensors.gyro.range x, y (150, 300 deg/s), for the filter's
          # saturation handling (agents/sensors.py)
          imu: {kind: imu, rate_hz: 180, params: {tau_s: 1.0, gyro_range_rps: [2.618, 5.236],
                                                  accel_range_mps2: 14.71}}
          trunk_pitch: {kind: joint, rate_hz: 180, params: {joint: trunk_pitch}}
          left_leg:
            kind: leg
            period_s: 0.012
            behaviors: {gait: {type: leg_gait}}   # follows the trunk's gait; motions inhibit it
            # knee range -150 deg (robot.joints); the whole-body motion's params repeat it
            # (behaviors/robot/soccer_layer.yaml)
            params: {knee_min_rad: -2.6}
            children:
              left_thigh_yaw:   {kind: joint, rate_hz: 180, params: {joint: left_thigh_yaw}}
              left_hip_roll:    {kind: joint, rate_hz: 180, params: {joint: left_hip_roll}}
              left_hip_pitch:   {kind: joint, rate_hz: 180, params: {joint: left_hip_pitch}}
              left_knee:        {kind: joint, rate_hz: 180, params: {joint: left_knee}}
              left_ankle_pitch: {kind: joint, rate_hz: 180, params: {joint: left_ankle_pitch}}
              left_ankle_roll:  {kind: joint, rate_hz: 180, params: {joint: left_ankle_roll}}
          right_leg:
            kind: leg
            period_s: 0.012
            behaviors: {gait: {type: leg_gait}}   # follows the trunk's gait; motions inhibit it
            params: {knee_min_rad: -2.6}
            children:
              right_thigh_yaw:   {kind: joint, rate_hz: 180, params: {joint: right_thigh_yaw}}
              right_hip_roll:    {kind: joint, rate_hz: 180, params: {joint: right_hip_roll}}
              right_hip_pitch:   {kind: joint, rate_hz: 180, params: {joint: right_hip_pitch}}
              right_knee:        {kind: joint, rate_hz: 180, params: {joint: right_knee}}
              right_ankle_pitch: {kind: joint, rate_hz: 180, params: {joint: right_ankle_pitch}}
              right_ankle_roll:  {kind: joint, rate_hz: 180, params: {joint: right_ankle_roll}}
          left_arm:
            kind: arm
            period_s: 0.012
            behaviors: {gait: {type: arm_gait}}
            children:
              left_shoulder_pitch: {kind: joint, rate_hz: 180, params: {joint: left_shoulder_pitch}}
              left_shoulder_roll:  {kind: joint, rate_hz: 180, params: {joint: left_shoulder_roll}}
              left_elbow:          {kind: joint, rate_hz: 180, params: {joint: left_elbow}}
          right_arm:
            kind: arm
            period_s: 0.012
            behaviors: {gait: {type: arm_gait}}
            children:
              right_shoulder_pitch: {kind: joint, rate_hz: 180, params: {joint: right_shoulder_pitch}}
              right_shoulder_roll:  {kind: joint, rate_hz: 180, params: {joint: right_shoulder_roll}}
              right_elbow:          {kind: joint, rate_hz: 180, params: {joint: right_elbow}}

world:
  field:
    # RoboCup Humanoid League KidSize field with coloured goals (rules 2008-2009). Goals (1.5 m
    # wide, 0.9 m crossbar, 0.5 m deep, 0.4 m walls, yellow and blue) and ball (standard orange
    # tennis ball) as the 2009 KidSize rules are summarised in IEEE Xplore document 5420187; the
    # 6 m x 4 m field inside the lines is the 2008/2009 figure as recalled, not verified against
    # the rule book. Jupp's own 2005 field was smaller.
    source: RoboCup Humanoid League rules 2009, KidSize
    length: 6 m             # rules 2009 (as recalled)
    width: 4 m              # rules 2009 (as recalled)
    border: 0.7 m           # chosen: carpet beyond the lines
    line_width: 5 cm        # chosen: typical painted line
    center_circle_diameter: 1.2 m   # chosen: scaled from the FIFA field
    carpet:
      friction: 1.0                  # chosen: felt-like carpet against a carbon sole
      contact_time_constant: 20 ms   # chosen: compliant carpet (a few mm of sink)
      contact_damping_ratio: 1.0     # chosen: critically damped, no bounce
  goals:
    width: 1.5 m            # rules 2009 (IEEE 5420187)
    height: 0.9 m           # rules 2009: crossbar height
    depth: 0.5 m            # rules 2009
    post_diameter: 10 cm    # chosen
    wall_height: 0.4 m      # rules 2009: goal wall
  ball:
    radius: 3.3 cm          # rules 2009: standard orange tennis ball (ITF: 6.54-6.86 cm diameter)
    mass: 57 g              # ITF tennis ball 56-59.4 g
    pos: 0.5 0 m            # chosen: half a metre in front of the robot
    rolling_friction: 1.5 mm   # chosen: a ball rolled at 1 m/s stops after about 2.2 m on carpet
    sliding_friction: 0.8   # chosen
  robots:
    - name: jupp
      pos: 0 0 m
      yaw: 0 deg

run:
  duration_s: 10
  seed: 0
  physics:
    rate: 900 Hz            # chosen: 3 steps per 300 Hz servo tick, 5 per 180 Hz board cycle
    integrator: implicitfast   # chosen: implicit joint damping (back-EMF) stays stable
    solver_iterations: 50      # chosen: MuJoCo's default
