"""Conservation laws of the rigid-spacecraft plant under the project's RK4."""

import numpy as np

from sim_core.scenario import validate
from sim_core.simulation import Simulation

J = [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]]


def _doc(**plant):
    return {
        "name": "conservation",
        "plant": {"kind": "rigid_spacecraft", "inertia": J, **plant},
        "controller": {"kind": "quaternion_pd", "kp": 0.0, "kd": 0.0},
        "integrator": {"step": 0.01, "duration": 100.0, "record_every": 100},
    }


def test_torque_free_conserves_momentum_and_energy():
    doc = _doc(initial={"q": [0.663, -0.6, 0.4, -0.2], "omega": [0.3, -0.2, 0.25]})
    sim = Simulation(validate(doc))
    s0 = sim.layout_plant(sim.x)
    H0, T0 = sim.plant.angular_momentum(s0), sim.plant.kinetic_energy(s0)
    sim.step(sim.n_steps)
    assert sim.t == 100.0
    s1 = sim.layout_plant(sim.x)
    H1, T1 = sim.plant.angular_momentum(s1), sim.plant.kinetic_energy(s1)
    assert np.linalg.norm(H1 - H0) / np.linalg.norm(H0) < 1e-9
    assert abs(T1 - T0)[0] / T0[0] < 1e-9
    # and it did tumble: the body rate changed direction
    assert np.linalg.norm(s1["omega"] - s0["omega"]) > 0.05


def test_wheels_and_body_conserve_total_momentum_with_friction():
    doc = _doc(
        initial={"q": [0.663, -0.6, 0.4, -0.2], "omega": [0.02, -0.01, 0.03]},
        wheels={"kind": "reaction_wheels", "friction": {"kind": "stribeck"}, "initial_speed": [50.0, -30.0, 5.0]},
    )
    doc["controller"] = {"kind": "quaternion_pd", "kp": 5.0, "kd": 10.0}
    doc["actuators"] = {"saturation": 1.0, "lag_time_constant": 0.05}
    sim = Simulation(validate(doc))
    H0 = sim.plant.angular_momentum(sim.layout_plant(sim.x))
    sim.step(sim.n_steps)
    s1 = sim.layout_plant(sim.x)
    H1 = sim.plant.angular_momentum(s1)
    assert np.linalg.norm(H1 - H0) / np.linalg.norm(H0) < 1e-9
    # momentum really moved between body and wheels
    assert np.abs(s1["wheel_speed"] - np.array([50.0, -30.0, 5.0])).max() > 10.0


def test_friction_spins_wheels_down_and_body_up():
    doc = _doc(wheels={"kind": "reaction_wheels", "friction": {"kind": "stribeck"}, "initial_speed": [100.0, 0, 0]})
    doc["integrator"]["duration"] = 10.0
    sim = Simulation(validate(doc))
    sim.step(sim.n_steps)
    s = sim.layout_plant(sim.x)
    # Coulomb + Stribeck + viscous ≈ 0.0072 N·m at 100 rad/s: ΔΩ ≈ 0.0072*10/0.0063 ≈ 11 rad/s
    assert 9.0 < 100.0 - s["wheel_speed"][0, 0] < 13.0
    assert s["omega"][0, 0] > 0  # the body picks up the spin the wheel loses
