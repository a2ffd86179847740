# jupp with its gait tuned in simulation: `jupp tune gait robots/jupp.yaml --write robots/jupp_fast.yaml` (benchmarks/tune.py).
# CMA-ES over the free gait params; objective (benchmarks/tune_objective.py, lower is
# better): falls, speed short of the targets, trunk sway and servo duty, mean over
# 3 seeds. Best: objective 0.3605 (the robot file's own values: 6.0288), study gait-jupp in studies/jupp.journal, trial 3.
# Limits: moved to what the tuned gait walks for 60 s without a fall (seed 2000, each limit alone, both ways; benchmarks/tune_write.py).
extends: jupp.yaml
agents:
  jupp:
    children:
      trunk:
        behaviors:
          gait:
            params:
              psi: 1.6595  # tuned, was 1.573; study gait-jupp trial 3: objective 0.3605
              a_shift_0: 0.1085  # tuned, was 0.12; study gait-jupp trial 3: objective 0.3605
              a_shift_speed: 0.0756  # tuned, was 0.08; study gait-jupp trial 3: objective 0.3605
              a_shift_lateral: 0.5989  # tuned, was 0.7; study gait-jupp trial 3: objective 0.3605
              foot_shift: -0.5321  # tuned, was -0.5; study gait-jupp trial 3: objective 0.3605
              a_short_0: 0.2191  # tuned, was 0.2; study gait-jupp trial 3: objective 0.3605
              a_short_speed: 1.834  # tuned, was 2; study gait-jupp trial 3: objective 0.3605
              a_load_speed: 0.4524  # tuned, was 0.5; study gait-jupp trial 3: objective 0.3605
              o_swing: -0.1912  # tuned, was -0.15; study gait-jupp trial 3: objective 0.3605
              foot_bal_p_speed: 0.0496  # tuned, was 0.08; study gait-jupp trial 3: objective 0.3605
              leg_bal_r_lateral: 0.9194  # tuned, was 1; study gait-jupp trial 3: objective 0.3605
              trunk_pitch_0: -0.0005  # tuned, was 0; study gait-jupp trial 3: objective 0.3605
              a_p_max: 0.524  # was 0.28; walks 32.4 cm/s for 60 s without a fall; study gait-jupp trial 3: objective 0.3605
              a_p_min: -0.3287  # was -0.34; walks 20.3 cm/s for 60 s without a fall; study gait-jupp trial 3: objective 0.3605
              a_r_max: 0.1352  # was 0.09; walks 8.2 cm/s for 60 s without a fall; study gait-jupp trial 3: objective 0.3605
              a_y_max: 0.6772  # was 0.6; walks 49.8 deg/s for 60 s without a fall; study gait-jupp trial 3: objective 0.3605
              # chosen (not tuned): slower command ramps than robots/jupp.yaml's 0.25 and 0.4 rad/s.
              # `jupp tune check` found two falls in seed 0's transitions with them, 3 s after a
              # forward + right command was changed abruptly to forward + turn near the envelope's
              # edge; with 0.15 and 0.25 rad/s the same commands walk
              ramp_p: 0.15
              ramp_y: 0.25
              # chosen (not tuned): combinations drawn in by the exponent 0.6 (robots/jupp.yaml's
              # diamond is 1). The limits above are each measured alone; on the diamond's surface
              # forward + turning (e.g. a_p 0.38 with a_y 0.2) fell within 4-8 s from standing,
              # and still at 0.8 of it, and the transitions' clamp puts every command beyond the
              # envelope there: 2 falls in seed 0's 1800 s. With 0.6 (forward + turning then meet
              # at about 0.54 of the diamond's surface): 0 falls in 1800 s on seeds 0, 1, 4 and 5.
              # Each axis alone keeps its limit.
              envelope_q: 0.6
