name: formation_sync
description: Four heterogeneous spacecraft on a ring graph (1-2-3-4-1) synchronising to the reference that only
  spacecraft 1 sees, under a consensus PD law; drop a link or the reference access live.
plant:
  kind: formation
  agents:
  - kind: agent
    inertia:
    - [20, 1.2, 0.9]
    - [1.2, 17, 1.4]
    - [0.9, 1.4, 15]
    q: [0.952875, 0.24606, -0.147636, 0.098424]
    omega: [0.0, 0.0, 0.0]
    slot: [10, 0, 0]
  - kind: agent
    inertia:
    - [15, 0, 0]
    - [0, 17, 0]
    - [0, 0, 20]
    q: [0.963968, -0.098796, 0.197592, 0.148194]
    omega: [0.0, 0.0, 0.0]
    slot: [0, 10, 0]
  - kind: agent
    inertia:
    - [18, 0.5, 0]
    - [0.5, 14, 0.3]
    - [0, 0.3, 16]
    q: [0.94673, 0.147327, 0.147327, -0.245545]
    omega: [0.0, 0.0, 0.0]
    slot: [-10, 0, 0]
  - kind: agent
    inertia:
    - [22, 0, 1]
    - [0, 19, 0]
    - [1, 0, 12]
    q: [0.963968, -0.197592, -0.098796, -0.148194]
    omega: [0.0, 0.0, 0.0]
    slot: [0, -10, 0]
  edges:
  - [0, 1]
  - [1, 2]
  - [2, 3]
  - [3, 0]
  reference_access: [0]
controller: {kind: consensus_pd, kp: 2.0, kd: 8.0, kw: 4.0}
actuators: {saturation: 1.0}
integrator: {step: 0.05, duration: 150.0}
metrics:
- {name: settling_time, kind: settling_time, signal: attitude_error_angle, threshold: 0.0175}
- {name: energy, kind: energy, signal: torque}
dispersions:
- {path: plant.agents.0.q, distribution: rotation, std: 10.0}
# How the lab names the laws, faults and gains (the names above stay the API paths).
display:
  laws:
    consensus_pd:
      label: "Consensus PD over the graph (demo)"
      description: "each spacecraft steers to the reference and to its neighbours over the communication graph"
      gains:
        kp: {symbol: "k_p", unit: "N·m", equation: "demo value"}
        kd: {symbol: "k_d", unit: "N·m·s/rad", equation: "demo value"}
        kw: {symbol: "k_w", unit: "N·m·s/rad", equation: "demo value", description: "relative-rate gain"}
