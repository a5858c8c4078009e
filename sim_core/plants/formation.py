"""A formation of N rigid spacecraft with heterogeneous inertias and a communication graph
(seed-003 §2; the core of the distributed-synchronization laws).

Each agent i follows the rigid-body equations of :mod:`sim_core.plants.rigid_spacecraft`
without wheels::

    q̇_i = ½ q_i ⊗ [0, ω_i],   J_i ω̇_i = -ω_i × J_i ω_i + u_i + d_i

States have shape ``(B, N, ...)``. The graph is an undirected adjacency matrix ``A`` (N×N,
symmetric, zero diagonal) and ``reference_access`` lists the agents that see the reference
(``b_i = 1``). Controllers read ``plant.adjacency`` and ``plant.reference_gain``; link faults
change them at run time.
"""

from __future__ import annotations

from typing import Literal, Optional, Sequence

import numpy as np
from pydantic import Field, model_validator

from sim_core.math import cross, quat_kinematics, quat_normalize
from sim_core.plants._base import Plant
from sim_core.registry import ComponentParams, register
from sim_core.types import Inertia, Quaternion, Vector3


class AgentParams(ComponentParams):
    kind: Literal["agent"] = "agent"
    inertia: Inertia
    q: Quaternion = [1.0, 0, 0, 0]
    omega: Vector3 = [0.0, 0, 0]
    slot: Vector3 = Field(default=[0.0, 0, 0], description="formation slot position for display, m")


class FormationParams(ComponentParams):
    kind: Literal["formation"] = "formation"
    agents: list[AgentParams] = Field(min_length=1)
    edges: Optional[list[list[int]]] = Field(default=None, description="undirected edges [i, j] (0-based)")
    adjacency: Optional[list[list[float]]] = Field(default=None, description="N×N symmetric weights (instead of edges)")
    reference_access: list[int] = Field(default=[0], description="agents (0-based) that see the reference")

    @model_validator(mode="after")
    def _graph(self):
        n = len(self.agents)
        if self.edges is not None and self.adjacency is not None:
            raise ValueError("give either edges or adjacency, not both")
        if self.adjacency is not None:
            a = np.asarray(self.adjacency, dtype=float)
            if a.shape != (n, n):
                raise ValueError(f"adjacency: expected {n}x{n}, got {a.shape}")
            if not np.allclose(a, a.T) or np.any(np.diag(a) != 0) or np.any(a < 0):
                raise ValueError("adjacency: expected symmetric, non-negative, zero diagonal")
        for k, e in enumerate(self.edges or []):
            if len(e) != 2 or not all(0 <= i < n for i in e) or e[0] == e[1]:
                raise ValueError(f"edges.{k}: expected two distinct agent indices in [0, {n - 1}], got {e}")
        for i in self.reference_access:
            if not 0 <= i < n:
                raise ValueError(f"reference_access: agent {i} not in [0, {n - 1}]")
        return self

    def adjacency_matrix(self) -> np.ndarray:
        n = len(self.agents)
        if self.adjacency is not None:
            return np.asarray(self.adjacency, dtype=float)
        a = np.zeros((n, n))
        edges = self.edges if self.edges is not None else [[i, (i + 1) % n] for i in range(n)] if n > 1 else []
        for i, j in edges:
            a[i, j] = a[j, i] = 1.0
        return a


@register("plant")
class Formation(Plant):
    Params = FormationParams
    family = "q"

    def __init__(self, params: Sequence[FormationParams]):
        super().__init__(params)
        n = {len(p.agents) for p in params}
        if len(n) > 1:
            raise ValueError("agents: the number of agents differs between members")
        self.n_agents = n.pop()
        self.J = np.asarray([[a.inertia for a in p.agents] for p in params])  # (B, N, 3, 3)
        self.J_inv = np.linalg.inv(self.J)
        self.q0 = np.asarray([[a.q for a in p.agents] for p in params])
        self.w0 = np.asarray([[a.omega for a in p.agents] for p in params])
        self.slots = np.asarray([[a.slot for a in p.agents] for p in params])
        self.adjacency = np.asarray([p.adjacency_matrix() for p in params])  # (B, N, N)
        b = np.zeros((len(params), self.n_agents))
        for k, p in enumerate(params):
            b[k, p.reference_access] = 1.0
        self.reference_gain = b  # (B, N)
        self.input_shape = (self.n_agents, 3)

    def state_shapes(self):
        return {"q": (self.n_agents, 4), "omega": (self.n_agents, 3)}

    def initial_state(self):
        return {"q": self.q0.copy(), "omega": self.w0.copy()}

    def derivative(self, t, s, u, d):
        w = s["omega"]
        H = np.einsum("bnij,bnj->bni", self.J, w)
        d = d if d.ndim == 3 else d[:, None, :]
        wdot = np.einsum("bnij,bnj->bni", self.J_inv, u + d - cross(w, H))
        return {"q": quat_kinematics(s["q"], w), "omega": wdot}

    def normalize(self, s):
        s["q"] = quat_normalize(s["q"])
        return s

    def derived_signals(self, sig, ref):
        """Synchronization errors of every spacecraft against spacecraft 1 (seed-003 P3, P4)."""
        from sim_core.controllers._sync_errors import pair_errors

        q_jn, w_jn = pair_errors(sig["q"], sig["omega"])
        return {"sync_attitude_error": q_jn[..., 0, 1:], "sync_rate_error": w_jn[..., 0, :]}

    def switch_table(self):
        """``graph.edge.I.J`` (the weight of the undirected link between spacecraft I and J,
        0 to cut it) and ``graph.reference_access.I`` (whether spacecraft I sees the reference)."""
        from sim_core.switches import finite, switch

        def set_edge(i, j, v):
            self.adjacency[:, i, j] = self.adjacency[:, j, i] = finite(v)

        def set_access(i, v):
            self.reference_gain[:, i] = 1.0 if v else 0.0

        n = self.n_agents
        out = []
        for i in range(n):
            out.append(switch(f"graph.reference_access.{i}", "bool", "Graph links", f"SC{i + 1} sees the reference",
                              lambda i=i: bool(self.reference_gain[0, i] > 0), lambda v, i=i: set_access(i, v)))
            out += [switch(f"graph.edge.{i}.{j}", "link", "Graph links", f"link SC{i + 1}-SC{j + 1}",
                           lambda i=i, j=j: float(self.adjacency[0, i, j]), lambda v, i=i, j=j: set_edge(i, j, v),
                           low=0.0, high=max(1.0, float(self.adjacency[0, i, j])))
                    for j in range(i + 1, n)]
        return out
