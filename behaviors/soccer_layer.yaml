# The soccer robot layer, merged over robots/jupp.yaml by the demos:
#   extends: [../robots/jupp.yaml, ../behaviors/soccer_layer.yaml]
# It adds the robot layer's percepts (behaviors/perception.py), the motion request actuator, the
# soccer skills (behaviors/soccer.py, each documents its activation and what it writes) with
# their inhibitions, and the whole-body motion behavior of the trunk (behaviors/motions/).
# A fragment, not a composition: it has no robot of its own.
agents:
  jupp:
    actuators:
      motion: {dtype: int, doc: "whole-body motion request: 0 none, 1/2 kick left/right, 3/4 get up front/back"}
    sensors:
      # ball: (seen, angle, distance, age, x, y), egocentric, filtered with odometry
      ball:
        aggregate: ball_filter
        shape: [6]
        source: [camera.ball_seen, camera.ball_angle_rad, camera.ball_distance_m, camera.ball_t_s,
                 trunk.gait_velocity]
      ball_seen: {function: pick, dtype: bool, inputs: [ball], params: {index: 0}}
      ball_angle_rad: {function: pick, unit: rad, inputs: [ball], params: {index: 1}}
      ball_distance_m: {function: pick, unit: m, inputs: [ball], params: {index: 2}}
      ball_age_s: {function: pick, unit: s, inputs: [ball], params: {index: 3}}
      # pose: (x, y, heading, fixes) in the field frame (x toward the yellow goal)
      pose:
        aggregate: self_localization
        shape: [4]
        source: [camera.goal_yellow_seen, camera.goal_yellow_angle_rad,
                 camera.goal_yellow_distance_m, camera.goal_yellow_t_s,
                 camera.goal_blue_seen, camera.goal_blue_angle_rad,
                 camera.goal_blue_distance_m, camera.goal_blue_t_s,
                 compass.heading_rad, trunk.gait_velocity]
        params: {goal_x_m: 3.0}          # world.field.length / 2
      heading_rad: {function: pick, unit: rad, inputs: [pose], params: {index: 2}}
      odometry: {aggregate: odometry, shape: [3], source: trunk.gait_velocity}
      # the target goal (yellow, +x): (angle, distance) egocentric
      goal: {function: goal_ego, shape: [2], inputs: [pose], params: {goal_x_m: 3.0}}
      alignment_rad: {function: ball_goal_alignment, unit: rad, inputs: [ball, goal]}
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
