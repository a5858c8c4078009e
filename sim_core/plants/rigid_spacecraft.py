"""Rigid spacecraft with an optional reaction-wheel cluster.

Equations (seed-000 eqs. 6-8 with §2.6's momentum-consistent signs)::

    q̇ = ½ q ⊗ [0, ω]
    J ω̇ = -ω × (J ω + G J_w Ω) + G (τ + d_f(Ω)) + d
    J_w Ω̇ = -τ - d_f(Ω)

``G`` (3×m) holds the wheel spin axes as columns, ``J_w`` the wheel axial inertias, ``Ω``
the wheel spin rates (``J_w Ω`` is each wheel's axial momentum), ``τ`` the motor torques
delivered to the body along the axes (the actuator channels) and ``d_f`` the friction torque
of :mod:`sim_core.actuators.wheel_friction`, which brakes the wheel and returns to the body.
Without disturbance the total momentum ``R(q)(J ω + G J_w Ω)`` is conserved exactly.
Friction is a function of ``Ω`` as in the paper (the wheel's speed relative to the body
differs from it by ``gᵀω``, a few 1e-3 rad/s against hundreds).

Without wheels the input is the body torque (3 channels, e.g. external torque or thrusters).
"""

from __future__ import annotations

from typing import Literal, Optional, Sequence

import numpy as np
from pydantic import Field, model_validator

from sim_core.actuators.wheel_friction import WheelFriction, WheelFrictionParams, friction_scalar
from sim_core.math import dcm_from_quat, quat_normalize
from sim_core.math.compiled import gufunc, kernel
from sim_core.math.functions import cross_into, matvec
from sim_core.math.quaternion import quat_kinematics_into
from sim_core.plants._base import Plant, State
from sim_core.registry import ComponentParams, register
from sim_core.stacking import common, stack
from sim_core.types import FiniteFloat, Inertia, PosFloat, Quaternion, Vector3


@kernel
def rigid_body_derivative_into(q, w, torque, h_wheels, J, J_inv, dq, dw):
    """One member's ``q̇ = ½ q ⊗ [0, ω]`` and ``ω̇ = J⁻¹(τ - ω × (J ω + h_w))`` (eqs. 7-8) into
    ``dq`` and ``dw``; ``τ`` is the total body torque, ``h_w`` the wheels' momentum ``G J_w Ω``."""
    # the 3x3 products are written out: matvec_into's loops run to the matrix's shape, which
    # the compiler cannot unroll, and this is the compiled loop's hottest line (+30% a step)
    for i in range(3):  # dw holds H = J ω + h_w, dq[:3] ω × H, then τ - ω × H (no scratch arrays)
        dw[i] = J[i, 0] * w[0] + J[i, 1] * w[1] + J[i, 2] * w[2] + h_wheels[i]
    cross_into(w, dw, dq)
    for i in range(3):
        dq[i] = torque[i] - dq[i]
    for i in range(3):
        dw[i] = J_inv[i, 0] * dq[0] + J_inv[i, 1] * dq[1] + J_inv[i, 2] * dq[2]
    quat_kinematics_into(q, w, dq)


@gufunc("(n),(m),(m),(m),(m,m),(m,m)->(n),(m)")
def rigid_body_derivative(q, w, torque, h_wheels, J, J_inv, dq, dw):
    rigid_body_derivative_into(q, w, torque, h_wheels, J, J_inv, dq, dw)


@kernel
def wheel_momentum_into(G, Jw, Om, out):
    """One member's wheel momentum in body axes, ``G J_w Ω``, into ``out`` (3)."""
    for i in range(3):
        s = 0.0
        for j in range(G.shape[1]):
            s += G[i, j] * (Jw[j] * Om[j])
        out[i] = s


@gufunc("(n,m),(m),(m)->(n)")
def wheel_momentum(G, Jw, Om, out):
    wheel_momentum_into(G, Jw, Om, out)


@kernel
def wheeled_body_derivative_into(q, w, Om, u, d, G, Jw, friction, J, J_inv, dq, dw, dOm, h_w, torque):
    """One member's eqs. 6-8 with wheels into ``dq``, ``dw``, ``dOm``: motor torques ``u``
    (one per wheel), friction ``d_f(Ω)`` with ``friction`` = (β_d, β_k, β_s, Ω_s) (all zero:
    none), body disturbance ``d``; ``h_w`` and ``torque`` (3) receive ``G J_w Ω`` and the
    total body torque ``d + G (u + d_f)``."""
    wheel_momentum_into(G, Jw, Om, h_w)
    for j in range(G.shape[1]):  # dOm holds u + d_f first
        df = friction_scalar(Om[j], friction[0], friction[1], friction[2], friction[3]) if friction[3] > 0.0 else 0.0
        dOm[j] = u[j] + df
    for i in range(3):
        s = 0.0
        for j in range(G.shape[1]):
            s += G[i, j] * dOm[j]
        torque[i] = d[i] + s
    for j in range(G.shape[1]):
        dOm[j] = -dOm[j] / Jw[j]
    rigid_body_derivative_into(q, w, torque, h_w, J, J_inv, dq, dw)


@gufunc("(n),(m),(w),(w),(m),(m,w),(w),(f),(m,m),(m,m)->(n),(m),(w)")
def wheeled_body_derivative(q, w, Om, u, d, G, Jw, friction, J, J_inv, dq, dw, dOm):
    wheeled_body_derivative_into(q, w, Om, u, d, G, Jw, friction, J, J_inv, dq, dw, dOm, np.empty(3), np.empty(3))


_NO_WHEELS = np.zeros(3)


class ReactionWheelsParams(ComponentParams):
    kind: Literal["reaction_wheels"] = "reaction_wheels"
    axes: list[Vector3] = Field(
        default=[[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]],
        description="spin axis of each wheel in body axes (unit vectors, one per wheel)",
    )
    inertia: list[PosFloat] = Field(default=[0.0063] * 3, description="axial inertia of each wheel, kg·m²")
    initial_speed: list[FiniteFloat] | None = Field(default=None, description="Ω(0) per wheel, rad/s (default 0)")
    friction: Optional[WheelFrictionParams] = None

    @model_validator(mode="after")
    def _shapes(self):
        m = len(self.axes)
        if m == 0:
            raise ValueError("axes: at least one wheel is needed")
        for i, a in enumerate(self.axes):
            if abs(np.linalg.norm(a) - 1.0) > 1e-6:
                raise ValueError(f"axes.{i}: expected a unit vector, norm is {np.linalg.norm(a):.6g}")
        if len(self.inertia) != m:
            raise ValueError(f"inertia: expected {m} values (one per wheel), got {len(self.inertia)}")
        if self.initial_speed is not None and len(self.initial_speed) != m:
            raise ValueError(f"initial_speed: expected {m} values, got {len(self.initial_speed)}")
        return self


class RigidInitial(ComponentParams):
    kind: Literal["initial"] = "initial"
    q: Quaternion = Field(default=[1.0, 0, 0, 0], description="attitude, scalar-first [w,x,y,z], body→inertial")
    omega: Vector3 = Field(default=[0.0, 0, 0], description="body rate, rad/s")


class RigidSpacecraftParams(ComponentParams):
    kind: Literal["rigid_spacecraft"] = "rigid_spacecraft"
    inertia: Inertia = Field(description="3x3 inertia about the centre of mass, kg·m² (or a diagonal)")
    wheels: Optional[ReactionWheelsParams] = None
    initial: RigidInitial = Field(default_factory=RigidInitial)


@register("plant")
class RigidSpacecraft(Plant):
    Params = RigidSpacecraftParams
    family = "q"

    def __init__(self, params: Sequence[RigidSpacecraftParams]):
        super().__init__(params)
        self.J = stack(params, "inertia")
        self.J_inv = np.linalg.inv(self.J)
        self.q0 = np.asarray([p.initial.q for p in params])
        self.w0 = np.asarray([p.initial.omega for p in params])
        has_wheels = {p.wheels is not None for p in params}
        if len(has_wheels) > 1:
            raise ValueError("wheels: present for some members only")
        self.wheels = params[0].wheels is not None
        if self.wheels:
            wp = [p.wheels for p in params]
            m = len(common(wp, "axes"))
            self.G = np.asarray(common(wp, "axes")).T  # (3, m)
            self.Jw = stack(wp, "inertia")  # (B, m)
            self.Omega0 = np.asarray([w.initial_speed or [0.0] * m for w in wp])
            fr = [w.friction for w in wp]
            self.friction = WheelFriction(fr) if fr[0] is not None else None
            #: ``(B, 4)``: the friction in :func:`wheeled_body_derivative_into`'s form (zeros: none)
            self.friction_params = self.friction.kernel_params() if self.friction is not None else np.zeros((len(wp), 4))
            self.input_shape = (m,)
        else:
            self.input_shape = (3,)

    def state_shapes(self):
        shapes = {"q": (4,), "omega": (3,)}
        if self.wheels:
            shapes["wheel_speed"] = self.input_shape
        return shapes

    def initial_state(self) -> State:
        s = {"q": self.q0.copy(), "omega": self.w0.copy()}
        if self.wheels:
            s["wheel_speed"] = self.Omega0.copy()
        return s

    def derivative(self, t, s, u, d):
        q, w = s["q"], s["omega"]
        out = {}
        if self.wheels:
            out["q"], out["omega"], out["wheel_speed"] = wheeled_body_derivative(
                q, w, s["wheel_speed"], u, d, self.G, self.Jw, self.friction_params, self.J, self.J_inv)
            return out
        out["q"], out["omega"] = rigid_body_derivative(q, w, d + u, _NO_WHEELS, self.J, self.J_inv)
        return out

    def normalize(self, s):
        s["q"] = quat_normalize(s["q"])
        return s

    def wheel_momentum(self, meas: dict) -> np.ndarray | float:
        """``G J_w Ω`` in body axes from the (measured) wheel speeds; 0 without wheels."""
        if not self.wheels:
            return 0.0
        return wheel_momentum(self.G, self.Jw, meas["wheel_speed"])

    def angular_momentum(self, s: State) -> np.ndarray:
        """Total angular momentum in inertial axes, ``R(q)(J ω + G J_w Ω)``."""
        H = matvec(self.J, s["omega"])
        if self.wheels:
            H = H + wheel_momentum(self.G, self.Jw, s["wheel_speed"])
        return matvec(dcm_from_quat(s["q"]), H)

    def kinetic_energy(self, s: State) -> np.ndarray:
        w = s["omega"]
        T = 0.5 * np.sum(w * matvec(self.J, w), -1)
        if self.wheels:
            T = T + 0.5 * np.sum(self.Jw * s["wheel_speed"] ** 2, -1)
        return T

    def truth(self, s):
        return dict(s)

    def control_signals(self, u):
        if self.wheels:
            return {"wheel_torque": u, "torque": matvec(self.G, u)}
        return {"torque": u}

    def default_allocation(self):
        return np.linalg.pinv(self.G) if self.wheels else None
