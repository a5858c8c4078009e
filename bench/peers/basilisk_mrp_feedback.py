"""The Basilisk peer of ``scenarios/peers/basilisk_mrp_feedback.yaml``.

Basilisk's own modules in one task at the integration step: ``spacecraft`` (hub, RK4),
``simpleNav`` (no noise), ``inertial3D`` (σ_R = 0), ``attTrackingError``, ``mrpFeedback``
(integral off: Ki = -1) and ``extForceTorque``. The effector is added to the task *after*
the controller, so the torque computed from the state at t_k acts over [t_k, t_k+1]: the
zero-order hold of the project's ``control_period = step``. (Added before the controller,
the effector would read the previous step's command, a one-step delay, and the two runs
would differ by about 1e-6 in q after 50 s.)
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np


@dataclass
class PeerRun:
    q: np.ndarray  # final attitude, scalar-first
    omega: np.ndarray
    steps: int
    wall: float  # seconds in ExecuteSimulation


def run_basilisk(
    inertia: np.ndarray,
    sigma0: np.ndarray,
    omega0: np.ndarray,
    K: float = 1.0,
    P: float = 6.0,
    step: float = 0.01,
    duration: float = 50.0,
) -> PeerRun:
    from Basilisk.architecture import messaging
    from Basilisk.fswAlgorithms import attTrackingError, inertial3D, mrpFeedback
    from Basilisk.simulation import extForceTorque, simpleNav, spacecraft
    from Basilisk.utilities import RigidBodyKinematics as rbk
    from Basilisk.utilities import SimulationBaseClass, macros

    I = [float(x) for x in np.asarray(inertia, dtype=float).ravel()]
    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess("dyn")
    proc.addTask(sim.CreateNewTask("task", macros.sec2nano(step)))

    sc = spacecraft.Spacecraft()
    sc.ModelTag = "sc"
    sc.hub.IHubPntBc_B = [I[0:3], I[3:6], I[6:9]]
    sc.hub.mHub = 750.0
    sc.hub.sigma_BNInit = [[float(v)] for v in sigma0]
    sc.hub.omega_BN_BInit = [[float(v)] for v in omega0]
    sim.AddModelToTask("task", sc)

    nav = simpleNav.SimpleNav()
    nav.ModelTag = "nav"
    nav.scStateInMsg.subscribeTo(sc.scStateOutMsg)
    sim.AddModelToTask("task", nav)

    ref = inertial3D.inertial3D()
    ref.ModelTag = "ref"
    ref.sigma_R0N = [0.0, 0.0, 0.0]
    sim.AddModelToTask("task", ref)

    err = attTrackingError.attTrackingError()
    err.ModelTag = "err"
    err.attNavInMsg.subscribeTo(nav.attOutMsg)
    err.attRefInMsg.subscribeTo(ref.attRefOutMsg)
    sim.AddModelToTask("task", err)

    ctrl = mrpFeedback.mrpFeedback()
    ctrl.ModelTag = "mrpFeedback"
    ctrl.K = float(K)
    ctrl.Ki = -1.0
    ctrl.P = float(P)
    ctrl.guidInMsg.subscribeTo(err.attGuidOutMsg)
    veh = messaging.VehicleConfigMsgPayload(ISCPntB_B=I)
    veh_msg = messaging.VehicleConfigMsg().write(veh)
    ctrl.vehConfigInMsg.subscribeTo(veh_msg)
    sim.AddModelToTask("task", ctrl)

    ext = extForceTorque.ExtForceTorque()
    ext.ModelTag = "ext"
    sc.addDynamicEffector(ext)
    ext.cmdTorqueInMsg.subscribeTo(ctrl.cmdTorqueOutMsg)
    sim.AddModelToTask("task", ext)

    state = sc.scStateOutMsg.recorder(macros.sec2nano(duration))
    sim.AddModelToTask("task", state)

    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(duration))
    t0 = time.perf_counter()
    sim.ExecuteSimulation()
    wall = time.perf_counter() - t0
    sigma = np.asarray(sc.scStateOutMsg.read().sigma_BN)
    omega = np.asarray(sc.scStateOutMsg.read().omega_BN_B)
    q = np.asarray(rbk.MRP2EP(sigma))
    if q[0] < 0:
        q = -q
    return PeerRun(q=q, omega=omega, steps=int(round(duration / step)), wall=wall)
