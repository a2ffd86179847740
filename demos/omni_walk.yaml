# Omnidirectional walking: scripted changes of walking direction, never stopping in between
# (the gait ramps every change). `jupp run demos/omni_walk.yaml`
extends: [../robots/jupp.yaml, ../behaviors/robot/soccer_layer.yaml]
description: scripted walking directions (forward, sideways, turning, combined)
agents:
  jupp:
    behaviors:
      omni: {type: walk_script, params: {script: [
        [0.0, 0.10, 0.0, 0.0], [5.0, 0.0, 0.03, 0.0], [10.0, 0.0, 0.0, 0.4],
        [15.0, 0.08, 0.0, 0.25], [20.0, -0.05, 0.0, 0.0], [25.0, 0.0, -0.03, -0.3],
        [30.0, 0.0, 0.0, 0.0]]}}
      get_up: {inhibits: [omni]}
      search_ball: {enabled: false}
      approach_ball: {enabled: false}
      circle_ball: {enabled: false}
      position_for_kick: {enabled: false}
      kick: {enabled: false}
      stay_in_field: {enabled: false}
world:
  ball: null
run:
  duration_s: 33
