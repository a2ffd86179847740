# The soccer robot layer, merged over robots/jupp.yaml by the demos:
#   extends: [../robots/jupp.yaml, ../behaviors/robot/soccer_layer.yaml]
# It adds the robot layer's percepts (behaviors/robot/perception.py), the motion request actuator, the
# soccer skills (behaviors/robot/soccer.py, each documents its activation and what it writes) with
# their inhibitions, and the whole-body motion behavior of the trunk (behaviors/body/motions/).
# A fragment, not a composition: it has no robot of its own.
agents:
  jupp:
    actuators:
      motion: {dtype: int, doc: "whole-body motion request: 0 none, 1/2 kick left/right, 3/4 get up front/back"}
    sensors:
      # the percepts' shapes, units and named fields come from their aggregators and functions
      # (behaviors/robot/perception.py: BALL, POSE, GOAL); the goal's x is world.field.length / 2
      # ball: (seen, angle_rad, distance_m, age_s, x_m, y_m), egocentric, filtered with odometry
      ball:
        aggregate: ball_filter
        source: [camera.ball_seen, camera.ball_angle_rad, camera.ball_distance_m, camera.ball_t_s,
                 trunk.gait_velocity]
      ball_seen: {function: field, dtype: bool, inputs: [ball], params: {name: seen}}
      ball_angle_rad: {function: field, unit: rad, inputs: [ball], params: {name: angle_rad}}
      ball_distance_m: {function: field, unit: m, inputs: [ball], params: {name: distance_m}}
      ball_age_s: {function: field, unit: s, inputs: [ball], params: {name: age_s}}
      # obstacle: the nearest robot seen, the ball filter's fields, egocentric, held with
      # odometry. gain 1: the newest sighting as it is (the nearest robot may be another one
      # from one image to the next, which no filter should average); gate_m 10 m: no sighting
      # is an outlier for that reason; seen for seen_timeout_s 8 s after the last sighting:
      # the robot being walked around leaves the 112 deg image as the avoidance turns it to
      # the side, and odometry carries the estimate past it (a pass takes 5-8 s); forget_s 10 s
      obstacle:
        aggregate: ball_filter
        source: [camera.robot_seen, camera.robot_angle_rad, camera.robot_distance_m,
                 camera.robot_t_s, trunk.gait_velocity]
        params: {gain: 1.0, gate_m: 10.0, seen_timeout_s: 8.0, forget_s: 10.0}
      # pose: (x_m, y_m, heading_rad, fixes) in the field frame (x toward the yellow goal)
      pose:
        aggregate: self_localization
        source: [camera.goal_yellow_seen, camera.goal_yellow_angle_rad,
                 camera.goal_yellow_distance_m, camera.goal_yellow_t_s,
                 camera.goal_blue_seen, camera.goal_blue_angle_rad,
                 camera.goal_blue_distance_m, camera.goal_blue_t_s,
                 compass.heading_rad, trunk.gait_velocity]
      heading_rad: {function: field, unit: rad, inputs: [pose], params: {name: heading_rad}}
      # odometry: (x_m, y_m, theta_rad) in the start frame
      odometry: {aggregate: odometry, source: trunk.gait_velocity}
      # the target goal (yellow, +x): (angle_rad, distance_m) egocentric
      goal: {function: goal_ego, inputs: [pose]}
      alignment_rad: {function: ball_goal_alignment, inputs: [ball, goal]}
      # the trunk's attitude rate (the x and y gyros): the kick waits until the trunk is still
      attitude_rate_rad_s: {aggregate: last, source: trunk.attitude_rate_rad_s}
    behaviors:
      # get_up detects (same `fallen` percept), logs and handles a fall here: the robot file's
      # fall_guard would count the tilts of the get-up routine as new falls
      fall_guard: {enabled: false}
      get_up:
        type: get_up
        priority: 10
        inhibits: [kick, stay_in_field, avoid_robots, search_ball, approach_ball, circle_ball,
                   position_for_kick, dribble]
      # max_sway_rad_s 0.18 rad/s: the kick stands on one leg for a second, which a trunk still
      # rocking from the stop tips over; the low-passed attitude rate (sway_s 0.3 s, about half
      # a step) is 0.2-0.5 rad/s walking and falls to 0.12-0.17 within a second of standing
      # (the gyros' noise floor). prepare_s 1.0 s (instead of a fixed 1.6 s for the sway to
      # decay): the gate measures it; sway_wait_s 1.5 s: how long the kick waits beyond
      # prepare_s for a still trunk before it gives up and walks again. max_start_sway_rad_s
      # 0.45 rad/s: the kick is decided only while the robot walks calmly (0.2-0.5 rad/s), not
      # while it rocks (1-2 rad/s peaks before the falls), which the stop would not calm.
      # check_y_tolerance_m 0.03 m: the stop shuffles the feet by 2-5 cm sideways relative to
      # the ball; the kick triggers within y_tolerance_m (0.02 m) while walking and, after the
      # stop, still kicks a ball up to 3 cm beside the foot's centre (the foot is 10 cm wide)
      # instead of walking away and positioning again (5 s)
      # predict_s 1.2 s: a kick decided as the smoothed ball entered the kick box while the
      # robot still walked across it found the ball 3-8 cm beside the foot after the stop (half
      # the kicks; each abort costs 3-5 s); the ball must also lie in the box after the
      # smoothed ball's lag (smooth_s 0.6 s) and the stop's ramp-down (~0.6 s) at the current
      # command (a tighter box, 0.012 m, aborted less but positioned 10 s longer)
      kick:
        type: kick
        priority: 5
        params: {max_sway_rad_s: 0.18, sway_wait_s: 1.5, sway_s: 0.3, prepare_s: 1.0,
                 check_y_tolerance_m: 0.03, max_start_sway_rad_s: 0.45, predict_s: 1.2}
        inhibits: [stay_in_field, avoid_robots, search_ball, approach_ball, circle_ball,
                   position_for_kick, dribble]
      # blend_s (s, every walking skill): an activation moves from 0 to 1 in at least this
      # time, so a hand-over blends the walking commands over about one gait cycle (1.3 s at
      # psi = 1.573 steps/s is two steps) instead of switching them in one tick; the gait's
      # own ramp (robots/jupp.yaml ramp_*) then follows without lag.
      # ramp (m/s^2, m/s^2, rad/s^2, every walking skill): the command changes at most this
      # fast, within the blend as well as inside one skill (a waypoint that moves, a circling
      # direction that reverses): 0.1 m/s^2 forward, 0.04 sideways and 0.25 rad/s^2 turning
      # are about 90 %, 90 % and 40 % of the gait's ramp_p, ramp_r, ramp_y at psi 1.573, so
      # the gait follows without lag; turning changes were the falls' common factor (0.3-0.6
      # rad/s within a second, jupp bench soccer), a reversal of +-0.4 rad/s now takes 3 s
      # end_margin_m 0.25 m in front of the goal: a ball within 0.3 m of the goal line between
      # the posts is kicked (or pushed) from 0.1 m behind it, where the 0.6 m side margin
      # turned the robot back to the centre again and again (the robot's centre leaves the
      # field only beyond the line)
      stay_in_field:
        type: stay_in_field
        inhibits: [search_ball, approach_ball, circle_ball, position_for_kick, dribble]
        params: {blend_s: 0.5, ramp: [0.1, 0.04, 0.25], end_margin_m: 0.25}
      # walking around a robot in the way (behaviors/robot/avoidance.py; its distances, pelvis
      # to pelvis, and bearings are its params' defaults, chosen there): it takes the walk from
      # the skills that walk to the ball, and hands it back once the robot is passed. Not
      # inhibited by stay_in_field but blended with it (the team layer's play_position, which
      # it inhibits, inhibits stay_in_field: the other way round would be a cycle)
      avoid_robots:
        type: avoid_robots
        inhibits: [search_ball, approach_ball, circle_ball, position_for_kick, dribble]
        params: {blend_s: 0.5, ramp: [0.1, 0.04, 0.25]}
      # turn_rps 0.8 rad/s: turning in place is the easy direction (bench walk sustains
      # 65 deg/s = 1.13 rad/s over 20 s); one turn in 7.9 s, so turn_s 9 s is a bit more
      search_ball:
        type: search_ball
        params: {blend_s: 0.5, ramp: [0.1, 0.04, 0.25], turn_rps: 0.8, turn_s: 9.0}
      # back_m 0.35 m: aim behind the ball on the goal->ball line (a bit beyond near_m's
      # positioning range of the kick pose, 0.1 m behind the ball), side_m 0.4 m out for a
      # robot in front of it, walking around it down to around_min_m 0.25 m from it: walking
      # forward around the ball beats circling it sideways (forward 0.14 m/s, sideways
      # 0.04 m/s); 0.4 m keeps the robot's path beyond the 0.25 m where circling takes over. It inhibits the near-ball skills while it
      # walks around (activation-weighted blending would average opposite directions).
      # view_rad 0.8 rad keeps the ball 8 deg inside the camera's 56 deg half field of view
      approach_ball:
        type: approach_ball
        inhibits: [circle_ball, position_for_kick]
        params: {blend_s: 0.5, ramp: [0.1, 0.04, 0.25], back_m: 0.35, side_m: 0.4, view_rad: 0.8,
                 around_min_m: 0.25}
      # flip_rad 0.2 rad: the way round reverses only after an overshoot this large (the
      # angle about the ball jitters by ~0.1 rad with the ball's percept)
      circle_ball:
        type: circle_ball
        inhibits: [position_for_kick, dribble]
        params: {blend_s: 0.5, ramp: [0.1, 0.04, 0.25], flip_rad: 0.2, forward_mps: 0.12}
      dribble: {type: dribble, enabled: false, inhibits: [position_for_kick],
                params: {blend_s: 0.5, ramp: [0.1, 0.04, 0.25]}}
      # contact_mps 0.05 m/s with the ball at the kick pose, up to forward_mps at slow_m
      # 0.3 m: the foot that touches the ball pushes it a little instead of stepping on it.
      # forward_mps 0.12 m/s here and in circle_ball: a_p 0.28 rad, the gait's a_p_max (the
      # gait clamps there anyway; the proportional pose command then keeps its direction)
      position_for_kick:
        type: position_for_kick
        params: {blend_s: 0.5, ramp: [0.1, 0.04, 0.25], contact_mps: 0.05, slow_m: 0.3,
                 forward_mps: 0.12}
    children:
      trunk:
        behaviors:
          # the limb kinematics of robots/jupp.yaml's legs and arms (eta_min, knee_min_rad,
          # elbow_flex_sign): the motion converts joint angles to the limbs' interfaces with them
          motion:
            type: motion
            inhibits: [gait, stand]
            params: {leg_eta_min: 0.875, knee_min_rad: -2.6, arm_eta_min: 0.5, elbow_flex_sign: 1.0}
