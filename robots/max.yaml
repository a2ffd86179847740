# Max, Jupp's 70 cm sibling (paper, section VI: "its larger sibling Max ... the parameters of the gait
# engine were adapted to the 70 cm robot Max within few minutes"). The paper gives only the height;
# everything else is chosen: Jupp's design (robots/jupp.yaml, which this file extends: servos,
# joints, sensors, agents, world) scaled by 70/60 in every length and by 3.0/2.3 in every mass
# (chosen: 3.0 kg, lighter than the cube law's 3.65 kg, as the paper's designs are weight-optimised).
# Built by the same code as Jupp: nothing in sim/ knows about either robot.
extends: jupp.yaml

robot:
  name: max
  height: 70 cm             # paper
  mass: 3.0 kg              # chosen (see above)
  leg_length: 32.67 cm      # chosen: Jupp's leg x 70/60; thigh = shank
  color: [0.35, 0.18, 0.12, 1.0]
  segments:                 # chosen: Jupp's segments, lengths x 70/60, masses x 3.0/2.3
    pelvis:           {pos: 0 0 0 m, size: 8.17 21 5.83 cm, geom_pos: 0 0 2.33 cm, mass: 326 g}
    left_hip_block:   {pos: 0 8.17 0 cm, size: 5.83 4.67 5.83 cm, geom_pos: 0 0 -1.17 cm, mass: 130 g}
    left_upper_thigh: {pos: 0 0 0 m, size: 4.67 5.25 4.67 cm, geom_pos: 0 0 -4.67 cm, mass: 104 g}
    left_thigh:       {pos: 0 0 0 m, size: 2.33 4.67 cm, geom_pos: 0 0 -11.67 cm, mass: 157 g}
    left_shank:       {pos: 0 0 -16.33 cm, size: 2.33 9.33 cm, geom_pos: 0 0 -8.17 cm, mass: 222 g}
    left_ankle_block: {pos: 0 0 -16.33 cm, size: 4.67 4.67 3.5 cm, geom_pos: 0 0 0 m, mass: 117 g}
    left_foot:        {pos: 0 0 0 m, size: 16.33 10.5 1.4 cm, geom_pos: 2.33 0.58 -3.38 cm, mass: 78 g}
    trunk:            {pos: 0 0 5.25 cm, size: 9.33 17.5 19.83 cm, geom_pos: 0 0 9.92 cm, mass: 613 g}
    head:             {pos: 0 0 19.83 cm, size: 8.17 8.17 8.17 cm, geom_pos: 0 0 4.08 cm, mass: 78 g}
    left_shoulder:    {pos: 0 10.5 18.08 cm, size: 3.5 2.33 3.5 cm, geom_pos: 0 1.17 0 cm, mass: 39 g}
    left_upper_arm:   {pos: 0 1.17 0 cm, size: 1.75 8.17 cm, geom_pos: 0 0 -6.42 cm, mass: 91 g}
    left_forearm:     {pos: 0 0 -12.83 cm, size: 1.4 9.33 cm, geom_pos: 0 0 -6.42 cm, mass: 52 g}
  sensors:
    accelerometer: {pos: 0 0 4.67 cm}   # Jupp's x 70/60
    gyro: {pos: 0 0 4.67 cm}
    camera: {pos: 5.25 0 17.5 cm}       # at the larynx, Jupp's x 70/60

world:
  robots:
    - name: max
      pos: 0 0 m
      yaw: 0 deg
# agents: Jupp's hierarchy, inherited (its root agent keeps the name `jupp`); only the gait
# constants that differ for Max are overridden here.
agents:
  jupp:
    children:
      trunk:
        behaviors:
          gait:
            params:
              # the gait values adapted to Max (paper VI: "within few minutes"); all else is Jupp's,
              # and l of eq (3) follows robot.leg_length (32.67 cm) by itself
              psi: 1.4               # chosen: a taller robot's lateral sway is a slower pendulum
                                     # (1.573 sqrt(60/70) = 1.46); 1.573 fell within 3 s, 1.35-1.4
                                     # walk forward for 60 s
