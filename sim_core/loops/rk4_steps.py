"""The pieces of a compiled RK4 segment that do not depend on the plant: the faults active at
a step's start, a stage's state, a recording, and a step's end (the RK4 sum, unit
quaternions, the divergence check). Inlined kernels, shared by the loops of the plants with faults and law
states (:mod:`~sim_core.loops.fault_tolerant_spacecraft`, :mod:`~sim_core.loops.spacecraft_formation`,
:mod:`~sim_core.loops.relative_pose`), so that those loops differ only in their derivative.

The first loops (rigid, wheeled, quadrotor) keep the array kernels' lines written out: on
their hot paths the shared array kernels cost 19-27 % (``bench/README.md``). They share the
RK4 sum itself (:func:`rk4_sum`, one entry's arithmetic, which inlines to the same code)."""

from __future__ import annotations

from sim_core.loops.divergence import first_out_of_range
from sim_core.math.compiled import kernel
from sim_core.math.quaternion import quat_normalize_into


@kernel
def faults_on_into(on, enabled, onset, end, t):
    """Which faults act in the step that starts at ``t`` (``FaultSet.active``), as 1.0/0.0 into ``on``."""
    for m in range(enabled.shape[0]):
        on[m] = 1.0 if enabled[m] != 0.0 and onset[m] <= t < end[m] else 0.0


@kernel
def stage_state_into(xs, xb, ks, s, h) -> float:
    """RK4 stage ``s``'s state into ``xs`` from the step's start ``xb`` and the earlier stages'
    derivatives ``ks`` (same order and sums as :mod:`sim_core.integrators.rk4`); returns the
    stage's time after the step's start."""
    n = xb.shape[0]
    if s == 0:
        for i in range(n):
            xs[i] = xb[i]
        return 0.0
    c = h if s == 3 else 0.5 * h
    for i in range(n):
        xs[i] = xb[i] + c * ks[s - 1, i]
    return c


@kernel
def rk4_sum(x, k1, k2, k3, k4, sixth):
    """One entry of the classical RK4 step, ``x + h/6 (k1 + 2 (k2 + k3) + k4)`` (``sixth``:
    h/6), in the order and grouping of :mod:`sim_core.integrators.rk4`, so that the compiled
    loops and the Python-stepped one round alike."""
    return x + sixth * (k1 + 2.0 * (k2 + k3) + k4)


@kernel
def step_end(xb, xn, ks, h, q_at, limit) -> int:
    """The RK4 sum into ``xn``, the quaternions starting at the offsets ``q_at`` made unit,
    and the divergence check: the first entry out of range (the member freezes and ``xb``
    stays), or -1 and ``xb`` takes the new state."""
    n = xb.shape[0]
    sixth = h / 6.0
    for i in range(n):
        xn[i] = rk4_sum(xb[i], ks[0, i], ks[1, i], ks[2, i], ks[3, i], sixth)
    for a in range(q_at.shape[0]):
        qa = xn[q_at[a]:q_at[a] + 4]
        quat_normalize_into(qa, qa)
    bad = first_out_of_range(xn, n, limit)
    if bad < 0:
        for i in range(n):
            xb[i] = xn[i]
    return bad


@kernel
def record_into(rec_x, rec_u, rec_c, rec_d, x, u, c, d):
    """One recording: the state ``x``, command ``u`` (flat), delivered channels ``c`` and
    disturbance ``d`` into the recording's rows (each as long as its row; the scratch
    vectors may be longer)."""
    for i in range(rec_x.shape[0]):
        rec_x[i] = x[i]
    for i in range(rec_u.shape[0]):
        rec_u[i] = u[i]
    for i in range(rec_c.shape[0]):
        rec_c[i] = c[i]
    for i in range(rec_d.shape[0]):
        rec_d[i] = d[i]
