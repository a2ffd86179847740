# max with its gait tuned in simulation: `jupp tune gait robots/max.yaml --write robots/max_fast.yaml` (benchmarks/tune.py).
# CMA-ES over the free gait params; objective (benchmarks/tune_objective.py, lower is
# better): falls, speed short of the targets, trunk sway and servo duty, mean over
# 3 seeds. Best: objective 1.7390 (the start values, robots/max.yaml's: 14.4618), study gait-max in studies/max.journal, trial 28 (of 41: the baseline and 5
# generations of 8, 3 seeds, 10 s per direction, 20 s of transitions, --target-scale 0.6).
# Limits: moved to what the tuned gait walks for 60 s without a fall (seed 2000, each limit alone, both ways; benchmarks/tune_write.py).
extends: max.yaml
agents:
  jupp:
    children:
      trunk:
        behaviors:
          gait:
            params:
              psi: 1.4277  # tuned, was 1.4; study gait-max trial 28: objective 1.7390
              a_shift_0: 0.1065  # tuned, was 0.12; study gait-max trial 28: objective 1.7390
              a_shift_speed: 0.0955  # tuned, was 0.08; study gait-max trial 28: objective 1.7390
              a_shift_lateral: 0.6442  # tuned, was 0.7; study gait-max trial 28: objective 1.7390
              foot_shift: -0.5148  # tuned, was -0.5; study gait-max trial 28: objective 1.7390
              a_short_0: 0.2003  # tuned, was 0.2; study gait-max trial 28: objective 1.7390
              a_short_speed: 1.7369  # tuned, was 2; study gait-max trial 28: objective 1.7390
              a_load_speed: 0.4378  # tuned, was 0.5; study gait-max trial 28: objective 1.7390
              o_swing: 0.0404  # tuned, was -0.15; study gait-max trial 28: objective 1.7390
              foot_bal_p_speed: 0.0361  # tuned, was 0.08; study gait-max trial 28: objective 1.7390
              leg_bal_r_lateral: 1.2034  # tuned, was 1; study gait-max trial 28: objective 1.7390
              trunk_pitch_0: 0.0085  # tuned, was 0; study gait-max trial 28: objective 1.7390
              # a_p_max: the writer's three values (0.304, 0.282, 0.263) fell; then by hand, 60 s
              # each on seed 2000: 0.24 walked (14.0 cm/s), 0.22 fell at 34.7 s, 0.2 walked
              a_p_max: 0.2  # was 0.28; walks 11.8 cm/s for 60 s without a fall; study gait-max trial 28: objective 1.7390
              a_p_min: -0.1806  # was -0.34; walks 10.6 cm/s for 60 s without a fall; study gait-max trial 28: objective 1.7390
              # a_r_max: not verified: the tuned gait walks sideways the other way (commanded right
              # at 0.0993 it walked 4.8 cm/s left for 60 s, commanded left 4.8 cm/s right), like
              # robots/max.yaml itself (2.1 cm/s left at a_r 0.0625 right); 0.09 is inherited
              a_y_max: 0.4101  # was 0.6; walks 17.2 deg/s for 60 s without a fall; study gait-max trial 28: objective 1.7390
