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
    behaviors:
      # get_up detects (same `fallen` percept), logs and handles a fall here: the robot file's
      # fall_guard would count the tilts of the get-up routine as new falls
      fall_guard: {enabled: false}
      get_up:
        type: get_up
        priority: 10
        inhibits: [kick, stay_in_field, search_ball, approach_ball, circle_ball,
                   position_for_kick, dribble]
      kick:
        type: kick
        priority: 5
        inhibits: [stay_in_field, search_ball, approach_ball, circle_ball, position_for_kick,
                   dribble]
      stay_in_field:
        type: stay_in_field
        inhibits: [search_ball, approach_ball, circle_ball, position_for_kick, dribble]
      search_ball: {type: search_ball}
      approach_ball: {type: approach_ball}
      circle_ball: {type: circle_ball, inhibits: [position_for_kick, dribble]}
      dribble: {type: dribble, enabled: false, inhibits: [position_for_kick]}
      position_for_kick: {type: position_for_kick}
    children:
      trunk:
        behaviors:
          # the limb kinematics of robots/jupp.yaml's legs and arms (eta_min, knee_min_rad,
          # elbow_flex_sign): the motion converts joint angles to the limbs' interfaces with them
          motion:
            type: motion
            inhibits: [gait, stand]
            params: {leg_eta_min: 0.875, knee_min_rad: -2.6, arm_eta_min: 0.5, elbow_flex_sign: 1.0}
