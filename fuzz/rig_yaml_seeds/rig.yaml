servo:
  rate_Hz: 10000
  velocity_filter_s: 0.001
  pid: {kp: 400, ki: 2000, kd: 8, anti_windup: clamp}
  limits: {torque_limit_Nm: 60, slew_limit_Nm_per_s: 1.0e5}
load: {mass_kg: 7.2, com_m: 0.25, inertia_kgm2: 0.5}
actuator: {num: [-5.014, 578], den: [1, 35.59, 604]}
q_filter: {num: [1], den: [1]}
disturbance: {rms_Nm: 10, bandwidth_Hz: 2, seed: 7}
