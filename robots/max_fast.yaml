# max with its gait tuned in simulation: `jupp tune gait robots/max.yaml --write robots/max_fast.yaml` (benchmarks/tune.py).
# CMA-ES over the free gait params; objective (benchmarks/tune_objective.py, lower is
# better): falls, speed short of the targets, trunk sway and servo duty, mean over
# 3 seeds. Best: objective 7.1423 (the robot file's own values: 14.4504), study gait-max in studies/max.journal, trial 4.
# Limits: moved to what the tuned gait walks for 60 s without a fall (seed 2000, each limit alone, both ways; benchmarks/tune_write.py).
extends: max.yaml
agents:
  jupp:
    children:
      trunk:
        behaviors:
          gait:
            params:
              psi: 1.2927  # tuned, was 1.4; study gait-max trial 4: objective 7.1423
              a_shift_0: 0.1239  # tuned, was 0.12; study gait-max trial 4: objective 7.1423
              a_shift_speed: 0.1398  # tuned, was 0.08; study gait-max trial 4: objective 7.1423
              a_shift_lateral: 0.7801  # tuned, was 0.7; study gait-max trial 4: objective 7.1423
              foot_shift: -0.523  # tuned, was -0.5; study gait-max trial 4: objective 7.1423
              a_short_0: 0.168  # tuned, was 0.2; study gait-max trial 4: objective 7.1423
              a_short_speed: 1.8207  # tuned, was 2; study gait-max trial 4: objective 7.1423
              a_load_speed: 0.7031  # tuned, was 0.5; study gait-max trial 4: objective 7.1423
              o_swing: -0.147  # tuned, was -0.15; study gait-max trial 4: objective 7.1423
              foot_bal_p_speed: 0.0571  # tuned, was 0.08; study gait-max trial 4: objective 7.1423
              leg_bal_r_lateral: 1.0229  # tuned, was 1; study gait-max trial 4: objective 7.1423
              trunk_pitch_0: 0.0756  # tuned, was 0; study gait-max trial 4: objective 7.1423
              a_p_max: 0.2911  # was 0.28; walks 13.6 cm/s for 60 s without a fall; study gait-max trial 4: objective 7.1423
              # a_p_min: not verified: the tuned gait fell at every value tried, down to -0.1857; the robot file's -0.34 is inherited
              a_r_max: 0.0976  # was 0.09; walks 4.6 cm/s for 60 s without a fall; study gait-max trial 4: objective 7.1423
              a_y_max: 0.5074  # was 0.6; walks 23.5 deg/s for 60 s without a fall; study gait-max trial 4: objective 7.1423
