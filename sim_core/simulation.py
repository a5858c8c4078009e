"""The Simulation: a scenario's components wired into one batched closed loop.

Per derivative evaluation at time t (continuous-time mode)::

    truth  = plant.truth(x_plant)
    meas   = sensors(truth)                 noise drawn per sample period and held
    meas  ← observer.estimate(x_obs, meas)  when an observer is active (ω̂ replaces ω)
    u_cmd  = controller(t, meas, ref)       (held over control_period in sampled mode)
    τ      = faults(lag(sat(A u_cmd)))      actuator chain
    ẋ      = [plant(t, x, D τ, d(t)), lag, observer(meas, D τ), controller states]

integrated by fixed-step RK4 (or scipy's RK45 per step as a reference). Switches — the
active controller, gains, each fault, noise, disturbance, the observer, graph links — can
change between steps; each change is recorded as an event ``(t, path, value)``, so that
scenario + seed + events reproduce a run exactly. A member whose state becomes non-finite
or exceeds ``divergence_limit`` is frozen and reported ``diverged`` with the state block and
time.
"""

from __future__ import annotations

import time as _time
from typing import Any, Callable, Iterable

import numpy as np

from sim_core import compiled_loop
from sim_core.actuators.chain import ActuatorChain
from sim_core.actuators.faults import FaultSet
from sim_core.controllers._base import BuildContext
from sim_core.disturbances.time_functions import Disturbance
from sim_core.integrators.reference import solve_ivp_step
from sim_core.integrators.rk4 import rk4_step
from sim_core.loops import Segment
from sim_core.math import euler321_from_quat, quat_angle, quat_error, quat_from_euler321
from sim_core.streaming_metrics import MetricStream
from sim_core.registry import component
from sim_core.recorder import Recorder
from sim_core.result import MemberStatus, Result
from sim_core.scenario import Scenario, ScenarioError, member_documents, validate
from sim_core.sensors.attitude_noise import AttitudeNoise
from sim_core.sensors.rate_gyro import RateGyro
from sim_core.state_layout import StateLayout
from sim_core.switches import Switch, switch

MAIN = "main"
#: member-recordings per compiled segment of a run: the segment's signals are computed in one
#: batched call, whose arrays should stay in cache (at most 512 recordings a segment)
_RECORD_BLOCK = 200_000


class Simulation:
    """Build with :meth:`from_document` (dispersions, overrides) or directly from one
    validated scenario (all members identical)."""

    def __init__(
        self,
        scenario: Scenario,
        members: int = 1,
        seed: int | None = None,
        member_offset: int = 0,
        member_scenarios: list[Scenario] | None = None,
        compiled: bool = True,
    ):
        self.scenario = scenario
        #: hand covered segments to the compiled closed loop (:mod:`sim_core.compiled_loop`);
        #: False steps every step in Python through the same kernels (for comparisons)
        self.compiled = compiled
        #: steps the last run stepped in Python, and why (None: every step ran compiled)
        self.python_steps, self.python_reason = 0, None
        self.seed = scenario.seed if seed is None else int(seed)
        scs = member_scenarios if member_scenarios is not None else [scenario] * members
        self.B = len(scs)
        self.member_ids = np.arange(member_offset, member_offset + self.B, dtype=np.uint64)
        self.member_offset = member_offset
        try:
            self._build(scs)
        except (ValueError, KeyError) as e:
            raise ScenarioError(f"{scenario.name}: {e}") from None
        self.reset()

    @classmethod
    def from_document(
        cls,
        doc: dict,
        members: int = 1,
        seed: int | None = None,
        member_offset: int = 0,
        source: str = "scenario",
        disperse: bool | None = None,
        compiled: bool = True,
    ) -> "Simulation":
        """Members ``member_offset ..`` of the scenario ``doc``. Dispersions are drawn when
        ``disperse`` is true; by default only for batches (``members > 1``), so that a single
        run is the nominal scenario."""
        base = validate(doc, source)
        seed = base.seed if seed is None else int(seed)
        if disperse is None:
            disperse = members > 1
        if not base.dispersions or not disperse:
            return cls(base, members=members, seed=seed, member_offset=member_offset, compiled=compiled)
        docs = member_documents(doc, members, seed, member_offset)
        scs = [validate(d, f"{source} (member {member_offset + i})") for i, d in enumerate(docs)]
        return cls(base, seed=seed, member_offset=member_offset, member_scenarios=scs, compiled=compiled)

    # ------------------------------------------------------------------ construction

    def _build(self, scs: list[Scenario]) -> None:
        sc = scs[0]
        self.plant = component("plant", sc.plant.kind)([s.plant for s in scs])
        self.ref = self._reference(scs)
        cmd_size = component("controller", sc.controller.kind).command_shape_for(self.plant)[-1]
        # the chain needs the channel shape for faults; build it with a placeholder first
        probe = ActuatorChain(sc.actuators, self.plant, FaultSet([[]] * self.B, (1,)), cmd_size)
        self.faults = FaultSet([s.faults for s in scs], probe.channel_shape)
        self.chain = ActuatorChain(sc.actuators, self.plant, self.faults, cmd_size)
        context = BuildContext(reference=self.ref, distribution=self.chain.D)
        self.controllers = {MAIN: component("controller", sc.controller.kind)(
            [s.controller for s in scs], self.plant, context=context)}
        for name, c in sc.controller_options.items():
            self.controllers[name] = component("controller", c.kind)(
                [s.controller_options[name] for s in scs], self.plant, context=context)
        self.observer = None
        if sc.observer is not None:
            self.observer = component("observer", sc.observer.kind)([s.observer for s in scs], self.plant)
        self.att_noise = AttitudeNoise(sc.sensors.attitude_noise) if sc.sensors.attitude_noise else None
        self.gyro = RateGyro(sc.sensors.rate_gyro) if sc.sensors.rate_gyro else None
        self.disturbance = Disturbance([s.disturbance for s in scs], self.plant.disturbance_shape[-1])
        integ = sc.integrator
        self.h = integ.step
        self.n_steps = integ.n_steps
        self.record_every = integ.record_every
        self.ctrl_every = None if integ.control_period is None else int(round(integ.control_period / integ.step))
        self.method = integ.method
        blocks: dict[str, tuple[int, ...]] = {}
        for k, v in self.plant.state_shapes().items():
            blocks[f"plant.{k}"] = v
        for k, v in self.chain.state_shapes().items():
            blocks[f"actuator.{k}"] = v
        if self.observer is not None:
            for k, v in self.observer.state_shapes().items():
                blocks[f"observer.{k}"] = v
        for name, c in self.controllers.items():
            for k, v in c.state_shapes().items():
                blocks[f"controller.{name}.{k}"] = v
        self.layout = StateLayout(blocks)
        # which block goes where in _split: (group, key, slice, shape), worked out once
        self._groups = []
        for k, sl in self.layout.slices.items():
            group, _, rest = k.partition(".")
            if group == "controller":
                name, _, rest = rest.partition(".")
                group = ("controller", name)
            self._groups.append((group, rest, sl, self.layout.blocks[k]))
        self._switches: dict[str, Switch] | None = None  # built on first use (switch_table)
        #: the switch state's version: each switch change (and a reset) makes a new one, so what
        #: derives from the switch state alone (which loop covers it, a loop's packed inputs) is
        #: worked out once per version. Switches change through set_switch only.
        self.switch_epoch = 0
        self._covered: tuple = (-1, None, None)
        self.limit = sc.divergence_limit
        self.timed_events = sorted(((e.t, e.path, e.value) for e in sc.events), key=lambda e: e[0])

    def _reference(self, scs: list[Scenario]) -> dict[str, np.ndarray]:
        qs = []
        for s in scs:
            r = s.reference
            if r.euler321_deg is not None:
                qs.append(quat_from_euler321(np.deg2rad(r.euler321_deg)))
            else:
                qs.append(np.asarray(r.quaternion if r.quaternion is not None else [1.0, 0, 0, 0]))
        q = np.asarray(qs)
        e = euler321_from_quat(q)
        return {
            "q": q,
            "omega": np.asarray([s.reference.omega for s in scs]),
            "p": np.asarray([s.reference.position for s in scs]),
            "euler": e[:, ::-1].copy(),  # [roll, pitch, yaw] for the quadrotor's Θ
        }

    # ------------------------------------------------------------------ state

    def reset(self) -> None:
        B = self.B
        parts = {f"plant.{k}": v for k, v in self.plant.initial_state().items()}
        self.t = 0.0
        self.k = 0
        self.active = MAIN
        self.observer_on = self.observer is not None
        self.events: list[tuple[float, str, Any]] = []
        self._event_i = 0
        self._noise_counter = {"q": None, "w": None}
        self._held: dict[str, Any] = {"noise_q": None, "noise_w": None, "u_cmd": None}
        x = self.layout.pack(parts, B)
        truth = self.plant.truth(self.layout_plant(x))
        meas = dict(truth)
        if self.observer is not None:
            for k, v in self.observer.initial_state(meas).items():
                parts[f"observer.{k}"] = v
        for name, c in self.controllers.items():
            for k, v in c.initial_state(meas).items():
                parts[f"controller.{name}.{k}"] = v
        self.x = self.layout.pack(parts, B)
        self.status = [MemberStatus() for _ in range(B)]
        self.frozen = np.zeros(B, dtype=bool)
        self.switch_epoch += 1

    def layout_plant(self, x: np.ndarray) -> dict[str, np.ndarray]:
        s = self.layout.unpack(x)
        return {k[6:]: v for k, v in s.items() if k.startswith("plant.")}

    def _split(self, x: np.ndarray):
        """Views of ``x`` (members first, then any further axes, then the state) grouped as
        (plant, actuator lag, observer, {controller: states})."""
        lead = x.shape[:-1]
        plant, obs, ctrl = {}, {}, {n: {} for n in self.controllers}
        lag = None
        for group, key, sl, shape in self._groups:
            v = x[..., sl].reshape(lead + shape)
            if group == "plant":
                plant[key] = v
            elif group == "observer":
                obs[key] = v
            elif group == "actuator":
                lag = v
            else:
                ctrl[group[1]][key] = v
        return plant, lag, obs, ctrl

    # ------------------------------------------------------------------ the closed loop

    def _sample(self, t: float, truth: dict[str, np.ndarray]) -> None:
        """Draw (or keep holding) the sensor noise for the step starting at ``t``."""
        for key, sensor, sig in (("q", self.att_noise, "q"), ("w", self.gyro, "omega")):
            if sensor is None or sig not in truth:
                continue
            counter = self.k if sensor.period is None else int(np.floor(t / sensor.period + 1e-9))
            if counter != self._noise_counter[key]:
                self._noise_counter[key] = counter
                self._held["noise_" + key] = sensor.sample(self.seed, self.member_ids, counter, truth[sig].shape)

    def _measure(self, t, truth, obs_states):
        meas = dict(truth)
        if self.att_noise is not None and "q" in truth:
            meas["q"] = self.att_noise.apply(truth["q"], self._held["noise_q"])
        if self.gyro is not None and "omega" in truth:
            meas["omega"] = self.gyro.apply(truth["omega"], self._held["noise_w"])
        est = {}
        if self.observer is not None:
            est = self.observer.estimate(obs_states, meas)
            if self.observer_on:
                meas.update(est)
                if self.observer.needs_true_disturbance:  # an oracle, documented per observer
                    meas["disturbance_true"] = self.disturbance(t)
        return meas, est

    def _stage(self, t: float, x: np.ndarray) -> tuple[dict[str, Any], tuple, np.ndarray]:
        """The stage-1 signals at ``(t, x)`` (``aux``: truth, measurement, estimate, command,
        actuator stages, plant input, disturbance, the active law's states), the state's blocks
        and the actuators' demand: everything :meth:`_deriv` adds the derivatives to, and all
        that :meth:`signals_now` needs (a live frame asks for it 30 times a second)."""
        plant_s, lag, obs_s, ctrl_s = blocks = self._split(x)
        truth = self.plant.truth(plant_s)
        meas, est = self._measure(t, truth, obs_s)
        if self.ctrl_every is None:
            u_cmd = self.controllers[self.active].command(t, meas, self.ref, ctrl_s[self.active])
        else:
            u_cmd = self._held["u_cmd"]
        demand = self.chain.channels(u_cmd)
        # faults switch at step boundaries, like live switches: a declared onset and a switch
        # flipped at the same time give the same run
        delivered = self.chain.output(self.t, demand, lag)
        u_plant = self.chain.to_plant(delivered)
        d = self.disturbance(t)
        aux = {"truth": truth, "meas": meas, "est": est, "command": u_cmd, "delivered": delivered,
               "before_faults": lag if lag is not None else demand,
               "u_plant": u_plant, "disturbance": d, "controller_states": ctrl_s[self.active]}
        return aux, blocks, demand

    def _deriv(self, t: float, x: np.ndarray):
        aux, (plant_s, lag, obs_s, ctrl_s), demand = self._stage(t, x)
        meas, delivered, u_plant, d = aux["meas"], aux["delivered"], aux["u_plant"], aux["disturbance"]
        parts = {f"plant.{k}": v for k, v in self.plant.derivative(t, plant_s, u_plant, d).items()}
        if lag is not None:
            parts["actuator.actuator_lag"] = self.chain.lag_derivative(demand, lag)
        if self.observer is not None:
            for k, v in self.observer.derivative(t, obs_s, meas, u_plant).items():
                parts[f"observer.{k}"] = v
        # only the active law's states evolve; an inactive one resumes where it stopped
        c = self.controllers[self.active]
        for k, v in c.derivative(t, meas, self.ref, ctrl_s[self.active], delivered).items():
            parts[f"controller.{self.active}.{k}"] = v
        return self.layout.pack(parts, self.B), aux

    def _apply_due_events(self) -> None:
        while self._event_i < len(self.timed_events) and self.timed_events[self._event_i][0] <= self.t + 1e-9:
            _, path, value = self.timed_events[self._event_i]
            self._event_i += 1
            self.set_switch(path, value)

    def _steps_before_next_event(self) -> int:
        """Steps that can run before a timed event falls due (the event applies at the
        start of the first step whose time reaches it)."""
        if self._event_i >= len(self.timed_events):
            return self.n_steps - self.k
        t_e = self.timed_events[self._event_i][0]
        k_e = int(np.ceil((t_e - 1e-9) / self.h - 1e-12))
        while k_e * self.h < t_e - 1e-9:
            k_e += 1
        while k_e > 0 and (k_e - 1) * self.h >= t_e - 1e-9:
            k_e -= 1
        return max(0, min(k_e, self.n_steps) - self.k)

    def _metrics_in_loop(self, stream) -> bool:
        """Whether the loop that runs the next segment samples the metrics itself (after the
        events due now, which may hand the run to another loop)."""
        self._apply_due_events()
        loop = self._coverage()[0]
        return loop is not None and compiled_loop.metrics_in_loop(loop, self, stream)

    def _coverage(self) -> tuple[Any, str | None]:
        """The compiled loop that covers the current switch state, or why none does
        (:func:`compiled_loop.coverage`), worked out again only once a switch changed."""
        if self._covered[0] != self.switch_epoch:
            self._covered = (self.switch_epoch, *compiled_loop.coverage(self))
        return self._covered[1:]

    def _compiled_segment(self, limit: int) -> int:
        """How many of the next ``limit`` steps may run compiled now (0: step in Python)."""
        if not self.compiled:
            self.python_reason = "compiled=False"
            return 0
        if self.frozen.all():
            return 0
        self._apply_due_events()
        why = self._coverage()[1]
        if why is not None:
            self.python_reason = why
            return 0
        return min(limit, self._steps_before_next_event())

    def _apply(self, seg: Segment) -> tuple[np.ndarray | None, dict | None]:
        """Take a compiled segment's outputs as this simulation's state; its recording."""
        self.x = seg.x
        self._held.update(seg.held)
        self._noise_counter.update(seg.counters)
        for b, col, t in seg.diverged:
            self.status[b] = MemberStatus("diverged", self.layout.block_of(col), t)
        self.frozen = seg.frozen
        self.k += seg.n
        self.t = self.k * self.h
        return seg.steps, seg.aux

    def _step_once(self) -> dict[str, Any]:
        self._apply_due_events()
        plant_s, lag, obs_s, ctrl_s = self._split(self.x)
        truth = self.plant.truth(plant_s)
        self._sample(self.t, truth)
        if self.ctrl_every is not None and self.k % self.ctrl_every == 0:
            meas, _ = self._measure(self.t, truth, obs_s)
            self._held["u_cmd"] = self.controllers[self.active].command(self.t, meas, self.ref, ctrl_s[self.active])
        with np.errstate(all="ignore"):
            if self.method == "rk4":
                x_new, aux = rk4_step(self._deriv, self.t, self.x, self.h)
            else:
                sc = self.scenario.integrator
                x_new, aux = solve_ivp_step(self._deriv, self.t, self.x, self.h, sc.rtol, sc.atol)
            # project onto manifolds (unit quaternions), written back into x_new
            plant_v, _, obs_v, _ = self._split(x_new)
            B = self.B
            for k, v in self.plant.normalize(dict(plant_v)).items():
                if v is not plant_v.get(k):
                    x_new[:, self.layout.slices[f"plant.{k}"]] = np.reshape(v, (B, -1))
            if self.observer is not None:
                for k, v in self.observer.normalize(dict(obs_v)).items():
                    if v is not obs_v.get(k):
                        x_new[:, self.layout.slices[f"observer.{k}"]] = np.reshape(v, (B, -1))
        self._check(x_new)
        x_new[self.frozen] = self.x[self.frozen]
        self.x = x_new
        self.k += 1
        self.t = self.k * self.h
        return aux

    def _check(self, x_new: np.ndarray) -> None:
        bad = ~np.all(np.isfinite(x_new) & (np.abs(x_new) < self.limit), axis=1) & ~self.frozen
        for b in np.flatnonzero(bad):
            col = int(np.flatnonzero(~(np.isfinite(x_new[b]) & (np.abs(x_new[b]) < self.limit)))[0])
            self.status[b] = MemberStatus("diverged", self.layout.block_of(col), float(self.t + self.h))
        self.frozen |= bad

    def step(self, n: int = 1) -> None:
        """Advance ``n`` steps (not past the scenario's duration)."""
        end = min(self.k + n, self.n_steps)
        while self.k < end:
            m = self._compiled_segment(end - self.k)
            if m > 0:
                self._apply(compiled_loop.advance(self._coverage()[0], self, m, record=False))
            else:
                self._step_once()

    # ------------------------------------------------------------------ signals

    def signals_now(self, aux: dict[str, Any] | None = None, only: set[str] | None = None) -> dict[str, np.ndarray]:
        """All recordable signals at the current state (or from a stage-1 ``aux``); with
        ``only``, the derived attitude signals not in it are left out (they cost more than
        the rest together on long compiled recordings)."""
        if aux is None:
            plant_s, lag, obs_s, ctrl_s = self._split(self.x)
            truth = self.plant.truth(plant_s)
            self._sample(self.t, truth)
            with np.errstate(all="ignore"):
                aux = self._aux_at_current()
        sig = {k: v for k, v in aux["truth"].items() if not k.startswith("_")}
        for k, v in aux["est"].items():
            if k in aux["truth"]:
                sig[f"{k}_hat"] = v
                sig[f"{k}_error"] = aux["truth"][k] - v
            else:
                sig[k] = v
        if self.att_noise is not None and "q" in aux["meas"]:
            sig["q_measured"] = aux["meas"]["q"]
        sig["command"] = aux["command"]
        sig["actuator_output"] = aux["delivered"]
        sig["actuator_before_faults"] = aux["before_faults"]
        sig.update(self.plant.control_signals(aux["u_plant"]))
        for k, v in aux.get("controller_states", {}).items():
            sig[f"controller_{k}"] = v
        sig.update(self.controllers[self.active].signals(aux["meas"], self.ref, aux.get("controller_states", {})))
        sig.update(self.plant.input_signals(aux["truth"], aux["u_plant"], aux["disturbance"]))
        if "lumped_disturbance" in sig and "disturbance_error" in sig:  # exact-derivative observer
            sig["disturbance_hat"] = sig["lumped_disturbance"] - sig["disturbance_error"]
            sig["disturbance_estimate_error"] = sig["disturbance_error"]
        elif "lumped_disturbance" in sig and "disturbance_hat" in sig:
            sig["disturbance_estimate_error"] = sig["lumped_disturbance"] - sig["disturbance_hat"]
        sig["disturbance"] = aux["disturbance"]
        if "q" in sig:
            # the reference against members first, then any agent and time axes
            qref = self.ref["q"].reshape(self.ref["q"].shape[:1] + (1,) * (sig["q"].ndim - 2) + (4,))
            qe = quat_error(sig["q"], qref)
            sig["attitude_error"] = qe
            if only is None or "attitude_error_angle" in only:
                sig["attitude_error_angle"] = quat_angle(qe)
            sig["attitude_error_vector"] = qe[..., 1:]
            if only is None or "euler321" in only:
                sig["euler321"] = euler321_from_quat(sig["q"])
        if "euler" in sig:
            ref_e = self.ref["euler"] if sig["euler"].ndim == 2 else self.ref["euler"][:, None, :]
            sig["euler_error"] = sig["euler"] - ref_e
        sig.update(self.plant.derived_signals(sig, self.ref))
        return sig

    def _aux_at_current(self) -> dict[str, Any]:
        """The stage-1 signals at the current state (:meth:`_stage`), the held command
        sampled first when it falls due now."""
        if self.ctrl_every is not None:
            plant_s, lag, obs_s, ctrl_s = self._split(self.x)
            meas, _ = self._measure(self.t, self.plant.truth(plant_s), obs_s)
            if self._held["u_cmd"] is None or self.k % self.ctrl_every == 0:
                self._held["u_cmd"] = self.controllers[self.active].command(self.t, meas, self.ref, ctrl_s[self.active])
        return self._stage(self.t, self.x)[0]

    def snapshot(self) -> dict[str, Any]:
        """Current time, state blocks and switches (copies)."""
        return {
            "t": self.t,
            "step": self.k,
            "state": {k: v.copy() for k, v in self.layout.unpack(self.x).items()},
            "switches": self.switches(),
            "status": [m.__dict__.copy() for m in self.status],
        }

    # ------------------------------------------------------------------ switches

    def switch_table(self) -> dict[str, Switch]:
        """Every live switch, by path: the controller choice, each law's gains and options, the
        observer toggle, then what each component declares (:mod:`sim_core.switches`)."""
        if self._switches is not None:
            return self._switches
        def choose(v):
            if v not in self.controllers:
                raise KeyError(f"unknown controller {v!r}; choices: {sorted(self.controllers)}")
            self.active = v

        table = [switch("controller", "choice", "Controller", "Controller", lambda: self.active, choose,
                        choices=list(self.controllers))]
        for name, c in self.controllers.items():
            prefix = "controller" if name == MAIN else f"controller_options.{name}"
            table += c.switch_table(prefix, name)
        if self.observer is not None:
            table.append(switch("observer", "bool", "Controller", f"Observer ({self.observer.kind})",
                                lambda: self.observer_on, lambda v: setattr(self, "observer_on", bool(v))))
        table += self.faults.switch_table()
        for sensor in (self.att_noise, self.gyro):
            if sensor is not None:
                table += sensor.switch_table()
        table += self.disturbance.switch_table()
        table += self.plant.switch_table()
        self._switches = {s.spec.path: s for s in table}
        return self._switches

    def switches(self) -> dict[str, Any]:
        """Every listed live switch path with its current value (member 0 for per-member gains)."""
        return {p: s.get() for p, s in self.switch_table().items() if s.spec.listed}

    def set_switch(self, path: str, value: Any) -> None:
        """Change a switch now; recorded as an event ``(t, path, value)``."""
        sw = self.switch_table().get(path)
        self.switch_epoch += 1  # before the change: one that fails half-way may have applied part of it
        try:
            if sw is None:
                raise KeyError(_unknown_switch(self, path, self.switch_table()))
            sw.set(value)
        except (KeyError, ValueError, IndexError, TypeError) as e:
            msg = e.args[0] if e.args else str(e)
            raise ValueError(f"switch {path!r}: {msg}") from None
        self.events.append((self.t, path, value))

    # ------------------------------------------------------------------ run

    def run(self, progress: Callable[[float], None] | None = None, record: Iterable[str] | None = None,
            record_every: int | None = None) -> Result:
        """Run to the end of the scenario. The metrics sample every ``integrator.record_every``-th
        step and the final time (:mod:`sim_core.streaming_metrics`), whatever is kept; the
        recording keeps ``record`` (default the scenario's list, with the metrics' signals)
        every ``record_every``-th step (default: the metrics' rate; rounded up to a multiple
        of it) and always the final time."""
        names = list(record) if record is not None else self.scenario.record
        if names is not None:  # kept with the recording, as the metrics' samples
            names = names + [m.signal for m in self.scenario.metrics if m.signal not in names]
        every = self.record_every
        keep_every = every if record_every is None else every * max(1, -(-int(record_every) // every))
        t0 = _time.perf_counter()
        k_start = self.k
        recorder = Recorder(names, self.B, self.k, self.n_steps, keep_every)
        stream = MetricStream(self.scenario.metrics, self.t, self.n_steps * self.h)
        only = (set(names) | stream.signals()) if names is not None else None
        report_every = max(1, self.n_steps // 200)
        next_report = report_every
        frozen_sig = None
        self.python_steps, self.python_reason = 0, None
        while True:
            at_end = self.k >= self.n_steps
            in_loop = False  # the metrics took these samples inside the compiled loop
            if at_end:
                steps = np.array([self.k])
                with np.errstate(all="ignore"):
                    sig = {k: v[:, None] for k, v in self.signals_now().items()}
            elif frozen_sig is not None or self.frozen.all():
                # every member has diverged and is frozen: the rest of the run repeats its last
                # state without integrating (a diverged batch costs no more than its divergence)
                if frozen_sig is None:
                    with np.errstate(all="ignore"):  # diverged members' signals are inf/nan by design
                        frozen_sig = {k: np.array(v)[:, None] for k, v in self.signals_now().items()}
                steps = np.array([self.k])
                sig = frozen_sig if self.k % every == 0 else None
                self.k += 1
                self.t = self.k * self.h
            elif (m := self._compiled_segment(min(self.n_steps - self.k, self._record_block() * (
                    keep_every if (can := self._metrics_in_loop(stream)) else every)))) > 0:
                in_loop = can
                if in_loop:
                    steps, rec_aux = self._apply(compiled_loop.advance_with_metrics(self._coverage()[0], self, m,
                                                                                    keep_every, stream))
                else:
                    steps, rec_aux = self._apply(compiled_loop.advance(self._coverage()[0], self, m, record=True))
                sig = None
                if len(steps):
                    with np.errstate(all="ignore"):
                        sig = self.signals_now(rec_aux, only=only)
            else:
                aux = self._step_once_keep_t()
                self.python_steps += 1
                sig = self.signals_now(aux) if aux is not None else None
                steps = np.array([self.k - 1])
                if sig is not None:
                    sig = {k: v[:, None] for k, v in sig.items()}
            if sig is not None:
                rec_t = steps * self.h
                recorder.add(steps, rec_t, sig)
                if not in_loop:
                    try:
                        with np.errstate(all="ignore"):
                            stream.feed(rec_t, sig)
                    except KeyError as e:
                        raise ScenarioError(f"{self.scenario.name}: {e.args[0]}") from None
            if at_end:
                break
            if progress is not None and self.k >= next_report:
                progress(self.k / self.n_steps)
                next_report = (self.k // report_every + 1) * report_every
        if progress is not None:
            progress(1.0)
        t, signals = recorder.recording()
        with np.errstate(all="ignore"):
            metrics = stream.values()
        reason = self.python_reason if self.python_steps else None
        return Result(
            scenario=self.scenario.name,
            t=t,
            signals=signals,
            metrics=metrics,
            events=list(self.events),
            members=[MemberStatus(**m.__dict__) for m in self.status],
            member_offset=self.member_offset,
            wall_time=_time.perf_counter() - t0,
            steps=self.k,
            info={"compiled": reason is None, "python_steps": self.python_steps,
                  **({"not_compiled": reason} if reason else {}), "steps_run": self.k - k_start},
        )

    def _record_block(self) -> int:
        return max(8, min(512, _RECORD_BLOCK // self.B))

    def _step_once_keep_t(self):
        """One step; returns the stage-1 signals at the step's start time when that time is
        a recording time, else None."""
        rec = self.k % self.record_every == 0
        self._rec_t = self.t
        aux = self._step_once()
        return aux if rec else None


def _unknown_switch(sim: "Simulation", path: str, table: dict[str, Switch]) -> str:
    """Why ``path`` is no switch, naming what is near it."""
    parts = path.split(".")
    head = parts[0]
    if head == "observer":
        return "this scenario has no observer"
    if head == "faults" and len(parts) == 3:
        if parts[1] not in sim.faults.names:
            return f"no fault named {parts[1]!r}; known: {sim.faults.names}"
        return "fault switches are enabled, value, onset"
    if head in ("controller", "controller_options") and len(parts) in (2, 3):
        name = MAIN if head == "controller" else parts[1]
        if name not in sim.controllers:
            return f"unknown controller {name!r}"
        law = sim.controllers[name]
        return f"controller {law.kind!r} has no gain {parts[-1]!r}; gains: {sorted(law.gains)}"
    if head == "sensors":
        known = sorted({p.split(".")[1] for p in table if p.startswith("sensors.")})
        if len(parts) < 2 or parts[1] not in known:
            return f"no sensor {parts[1] if len(parts) > 1 else ''!r} in this scenario"
        return f"unknown sensor switch {parts[-1]!r}"
    if head == "graph":
        return "graph switches are graph.edge.I.J and graph.reference_access.I (I < J, agents of this formation)"
    return "unknown switch; see Simulation.switches() for the list"
