"""The scenario document: the single source of truth for what a run is.

A scenario names the plant, actuators, faults with onset times, sensors and noise,
disturbances, observer, controller (and the alternatives a user may switch to), reference,
integrator, recorded signals, metrics, Monte Carlo dispersions, seed, timed events and the
paper claims it carries. It is validated by :class:`Scenario`; ``attlab schema`` prints the
JSON Schema. Files are YAML read with a safe loader only (libyaml's ``CSafeLoader`` when PyYAML has it).

Overrides and dispersions address fields by dotted path (``plant.initial.omega``,
``controller.kp``, ``faults.0.value``) on the document before validation, so that every
member of a batch is itself a valid scenario.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Literal, Optional, Union

import numpy as np
import yaml
from pydantic import BaseModel, Field, ValidationError, model_validator

import sim_core.controllers  # noqa: F401  (registers the laws)
import sim_core.observers  # noqa: F401
import sim_core.plants  # noqa: F401
from sim_core.actuators.chain import ActuatorParams
from sim_core.actuators.faults import FaultParams
from sim_core.disturbances.time_functions import disturbance_model
from sim_core.registry import component, components, load_plugins, params_union
from sim_core.sensors.attitude_noise import AttitudeNoiseParams
from sim_core.sensors.rate_gyro import RateGyroParams
from sim_core.types import FiniteFloat, NonNegFloat, PosFloat, Quaternion, Vector3

load_plugins()  # components of other installed packages, before the model is built from the registry
PlantParams = params_union("plant")
DisturbanceParams = disturbance_model()
ControllerParams = params_union("controller")
_obs = components("observer")
ObserverParams = params_union("observer") if _obs else type(None)

MAX_STEPS = 50_000_000


class _Model(BaseModel):
    model_config = {"extra": "forbid"}


class Sensors(_Model):
    attitude_noise: Optional[AttitudeNoiseParams] = None
    rate_gyro: Optional[RateGyroParams] = None


class Reference(_Model):
    """Fixed reference (regulation): attitude, rate, and for the pose plant a position."""

    quaternion: Optional[Quaternion] = Field(default=None, description="q_r [w,x,y,z]")
    euler321_deg: Optional[Vector3] = Field(default=None, description="[yaw, pitch, roll] in degrees, instead of quaternion")
    omega: Vector3 = Field(default=[0.0, 0, 0], description="ω_r, rad/s")
    position: Vector3 = Field(default=[0.0, 0, 0], description="p_r (relative-pose plant), m")

    @model_validator(mode="after")
    def _one(self):
        if self.quaternion is not None and self.euler321_deg is not None:
            raise ValueError("give quaternion or euler321_deg, not both")
        return self


class Integrator(_Model):
    method: Literal["rk4", "solve_ivp"] = Field(default="rk4", description="fixed-step RK4, or scipy's RK45 as a reference")
    step: PosFloat = Field(description="integration step h, s")
    duration: PosFloat = Field(description="simulated time, s")
    control_period: Optional[PosFloat] = Field(
        default=None,
        description="controller sample period with zero-order hold (multiple of step); null = continuous-time",
    )
    record_every: int = Field(default=1, ge=1, description="record every n-th step")
    rtol: PosFloat = 1e-10
    atol: PosFloat = 1e-12

    @model_validator(mode="after")
    def _consistent(self):
        n = self.duration / self.step
        if abs(n - round(n)) > 1e-6 * max(1.0, n):
            raise ValueError(f"duration ({self.duration}) must be a whole number of steps ({self.step})")
        if round(n) > MAX_STEPS:
            raise ValueError(f"duration/step = {round(n)} steps; at most {MAX_STEPS}")
        if self.control_period is not None:
            k = self.control_period / self.step
            if k < 1 - 1e-9 or abs(k - round(k)) > 1e-6:
                raise ValueError("control_period must be a whole multiple of step")
        return self

    @property
    def n_steps(self) -> int:
        return int(round(self.duration / self.step))


class Metric(_Model):
    name: str
    kind: Literal[
        "settling_time", "steady_state_error", "steady_state_max", "overshoot", "energy", "effort", "rmse", "final",
        "max", "max_abs", "euler_path_length", "crossing", "path_length",
    ]
    signal: str = Field(description="recorded signal name (its norm over components is used)")
    component: Optional[int] = Field(default=None, description="use one component instead of the norm")
    reduce: Literal["norm", "max_abs"] = Field(default="norm", description="reduce components by the Euclidean norm or the largest |component|")
    threshold: Optional[NonNegFloat] = Field(default=None, description="settling threshold")
    window: Optional[PosFloat] = Field(default=None, description="final window (steady-state kinds, rmse), s")
    until: Optional[PosFloat] = Field(default=None, description="integrate energy/effort only up to this time, s")
    agent: Optional[Union[int, list[int]]] = Field(default=None, description="formation member(s) (default all)")

    @model_validator(mode="after")
    def _needs(self):
        if self.kind == "settling_time" and self.threshold is None:
            raise ValueError("settling_time needs threshold")
        return self


class Dispersion(_Model):
    path: str = Field(description="dotted path of a number or list in this document, e.g. plant.initial.omega")
    distribution: Literal["normal", "uniform", "rotation", "quaternion_vector_uniform", "grid"] = Field(
        description="normal/uniform: offsets added to the value; rotation: a random rotation of std degrees; "
        "quaternion_vector_uniform: a unit quaternion whose vector part is uniform in [low, high] per component; "
        "grid: member i adds low + (high - low) j/(count - 1), j = (i // stride) mod count, times scale")
    std: NonNegFloat = Field(default=0.0, description="normal: standard deviation; rotation: angle std in degrees")
    low: FiniteFloat = 0.0
    high: FiniteFloat = 0.0
    count: int = Field(default=2, ge=2, le=100_000, description="grid: number of levels from low to high")
    stride: int = Field(default=1, ge=1, le=10_000_000, description="grid: members per level (to nest grids)")
    scale: Optional[list[FiniteFloat]] = Field(default=None, description="grid: per-component factor of the offset")


CLAIM_KINDS = ("reproduces", "calibrated", "modified", "check", "known-mismatch")


class Claim(_Model):
    """One statement of the paper and the metric that tests it.

    ``kind`` says what evidence the claim is: ``reproduces`` (the paper's number or comparison
    under the paper's conditions, with a tolerance that could fail), ``calibrated`` (it holds
    because we chose a free parameter for it; the reason says what was tuned and how sensitive
    it is), ``modified`` (it holds for a scheme we changed or substituted, e.g. a stand-in),
    ``check`` (true by construction: an implementation check, not a result) or
    ``known-mismatch`` (the paper's statement does not hold here; the reason says why). Every
    claim is evaluated whatever its kind."""

    id: str
    quote: str = Field(description="the paper's words")
    figure: Optional[str] = None
    metric: str = Field(description="name of a metric of this scenario, or 'a - b' / 'a / b' of two metrics")
    member: int = 0
    aggregate: Literal["member", "mean", "max", "min", "median"] = Field(
        default="member", description="one member's metric, or the mean/max/min/median over members")
    paper: Optional[FiniteFloat] = Field(default=None, description="the paper's value, as the paper gives it (null if it gives none)")
    bound: Optional[FiniteFloat] = Field(
        default=None, description="our threshold when it is not the paper's value (the claim tests against it; "
        "the reason says where it comes from)")
    relation: Literal["approx", "less_than", "greater_than", "at_most", "within_factor"] = Field(
        default="approx",
        description="at_most: measured <= reference + tolerance (hard bounds); within_factor: reference/tolerance <= measured <= reference*tolerance")
    tolerance: NonNegFloat = Field(default=0.0, description="absolute tolerance for approx; margin for less/greater")
    kind: Literal[CLAIM_KINDS] = Field(description="what evidence the claim is: " + ", ".join(CLAIM_KINDS))
    reason: Optional[str] = None

    @model_validator(mode="after")
    def _reason(self):
        if self.kind in ("known-mismatch", "calibrated", "modified") and not self.reason:
            raise ValueError(f"claim {self.id}: a {self.kind} claim states its reason")
        if self.bound is not None and not self.reason:
            raise ValueError(f"claim {self.id}: a bound of ours states its reason")
        return self

    @property
    def reference(self) -> float:
        """The value the relation compares with: our bound if given, else the paper's, else 0."""
        return self.bound if self.bound is not None else (self.paper if self.paper is not None else 0.0)


class Figure(_Model):
    """A figure of the paper, drawn by ``attlab report`` from this scenario's variants."""

    id: str = Field(description="e.g. 'Fig. 5'")
    title: str
    signal: str
    variants: Optional[list[str]] = Field(default=None, description="variants overlaid (default all)")
    component: Optional[int] = Field(default=None, description="one component (default: all, or the norm)")
    norm: bool = Field(default=False, description="plot the Euclidean norm over components")
    cumulative_energy: bool = Field(default=False, description="plot ∫‖signal‖² dt instead")
    path3d: bool = Field(default=False, description="3-D path: the 3-2-1 Euler angles of a quaternion signal, "
                         "or a 3-vector signal as it is (e.g. a relative position)")
    log: bool = False
    t_max: Optional[PosFloat] = None
    all_members: bool = Field(default=False, description="draw every member of a batch (a family of curves)")
    bands: list[FiniteFloat] = Field(default=[], description="draw ±value lines (constraint bounds), in plotted units")
    scale: FiniteFloat = Field(default=1.0, description="factor applied to the signal before plotting (e.g. 57.29578 for degrees)")
    ylabel: str = ""


class DisplayName(_Model):
    """How the lab names one component: a short label and a one-line description."""

    label: str = Field(min_length=1, max_length=120, description="e.g. 'Proposed: finite-time observer (19)-(20) + law (65)'")
    description: str = Field(default="", max_length=400, description="one line: what it is, where it comes from")


class GainName(_Model):
    """How the lab shows one gain: its symbol, its unit and the equation it comes from."""

    symbol: str = Field(min_length=1, max_length=40, description="e.g. 'k₁'")
    unit: str = Field(min_length=1, max_length=40, description="e.g. 'N·m', '1/s'; '1' for a dimensionless gain")
    equation: Optional[str] = Field(default=None, max_length=80, description="e.g. '(65)', 'Table 2', 'ours'")
    description: str = Field(default="", max_length=200)


class ComponentNames(DisplayName):
    gains: dict[str, GainName] = Field(default={}, description="by parameter name of this component kind")


class Display(_Model):
    """Display names of a scenario's components (the file's names stay the API paths).

    A law's or an observer's names are given by its kind, so that a variant switching the
    main law to another kind shows that kind's names; ``controllers`` names a controller by
    its switch name (``main`` or a ``controller_options`` key) where the kind's label is not
    enough (two uses of one law)."""

    laws: dict[str, ComponentNames] = Field(default={}, description="by controller kind: its label and its gains")
    observers: dict[str, ComponentNames] = Field(default={}, description="by observer kind")
    controllers: dict[str, DisplayName] = Field(
        default={}, description="by controller name (main or a controller_options key): overrides the law's label")
    faults: dict[str, DisplayName] = Field(
        default={}, description="by fault name (names of faults a variant brings are allowed: a variant replaces "
        "the fault list but cannot take names away from this mapping)")

    @model_validator(mode="after")
    def _known_kinds(self):
        for family, entries in (("controller", self.laws), ("observer", self.observers)):
            known = components(family)
            where = "laws" if family == "controller" else "observers"
            for kind, names in entries.items():
                if kind not in known:
                    raise ValueError(f"display.{where}.{kind}: no {family} kind {kind!r}; known: {sorted(known)}")
                params = [n for n in component(family, kind).Params.model_fields if n != "kind"]
                for g in names.gains:
                    if g not in params:
                        raise ValueError(f"display.{where}.{kind}.gains.{g}: {family} {kind!r} has no parameter "
                                         f"{g!r}; parameters: {params}")
        return self


class Event(_Model):
    t: NonNegFloat
    path: str
    value: Any


class Scenario(_Model):
    name: str = Field(pattern=r"^[A-Za-z0-9_.\-]+$")
    description: str = ""
    plant: PlantParams
    controller: ControllerParams
    controller_options: dict[str, ControllerParams] = Field(
        default={}, description="alternative laws the live lab can switch to by name"
    )
    observer: Optional[ObserverParams] = Field(default=None, description="rate/disturbance observer; null = measured rates")
    actuators: ActuatorParams = Field(default_factory=ActuatorParams)
    faults: list[FaultParams] = []
    sensors: Sensors = Field(default_factory=Sensors)
    disturbance: DisturbanceParams = Field(default_factory=DisturbanceParams)
    reference: Reference = Field(default_factory=Reference)
    integrator: Integrator
    record: Optional[list[str]] = Field(default=None, description="signals to record (default: all)")
    metrics: list[Metric] = []
    dispersions: list[Dispersion] = []
    events: list[Event] = Field(default=[], description="timed switch changes applied during the run")
    seed: int = Field(default=0, ge=0, lt=2**63)
    divergence_limit: PosFloat = Field(default=1e8, description="any state beyond this magnitude is divergence")
    claims: list[Claim] = []
    verify_members: int = Field(default=1, ge=1, le=10_000, description="members the claims are evaluated over (Monte Carlo cases)")
    variants: dict[str, dict[str, Any]] = Field(
        default={},
        description="named variants of this case: dotted paths to values; a mapping merges into the "
        "mapping it replaces unless it names a different component kind",
    )
    figures: list[Figure] = []
    display: Display = Field(default=Display(), description="display names of the laws, observers, faults and gains")

    @model_validator(mode="after")
    def _compatible(self):
        pk = self.plant.kind
        for where, c in [("controller", self.controller)] + [
            (f"controller_options.{k}", v) for k, v in self.controller_options.items()
        ]:
            cls = component("controller", c.kind)
            if pk not in cls.plants:
                raise ValueError(f"{where}: {c.kind!r} is for plants {sorted(cls.plants)}, not {pk!r}")
        if self.observer is not None:
            cls = component("observer", self.observer.kind)
            if pk not in cls.plants:
                raise ValueError(f"observer: {self.observer.kind!r} is for plants {sorted(cls.plants)}, not {pk!r}")
        names = [m.name for m in self.metrics]
        if len(set(names)) != len(names):
            raise ValueError("metrics: names must be unique")
        controllers = ["main", *self.controller_options]
        for name in self.display.controllers:
            if name not in controllers:
                raise ValueError(f"display.controllers.{name}: no controller {name!r}; this scenario has {controllers}")
        return self


class ScenarioError(ValueError):
    """A scenario that cannot be used; the message names the file, field path and problem."""


def format_validation_error(err: ValidationError, source: str = "scenario") -> str:
    lines = [f"{source}: invalid scenario"]
    for e in err.errors():
        loc = ".".join(str(x) for x in e["loc"]) or "(document)"
        msg = e["msg"]
        lines.append(f"  {loc}: {msg}")
    return "\n".join(lines)


def field_errors(err: ValidationError) -> list[dict[str, str]]:
    """``[{path, message}]`` for APIs."""
    return [{"path": ".".join(str(x) for x in e["loc"]), "message": e["msg"]} for e in err.errors()]


MAX_FILE_BYTES = 2_000_000


def _mergeable(a: Any, b: Any) -> bool:
    """Two mappings merge key by key unless they are components of different kinds."""
    if not (isinstance(a, dict) and isinstance(b, dict)):
        return False
    return "kind" not in b or a.get("kind") == b.get("kind")


def _deep_merge(base: dict, top: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in top.items():
        out[k] = _deep_merge(out[k], v) if _mergeable(out.get(k), v) else copy.deepcopy(v)
    return out


def read_document(path: str | Path, _depth: int = 0) -> dict:
    """Read a YAML scenario file (safe loader only) into a plain dict.

    ``extends: other.yaml`` (a file beside this one) merges this document over that one:
    mappings merge key by key, anything else replaces."""
    doc = _read_yaml(path)
    if "extends" in doc:
        parent = doc.pop("extends")
        if not isinstance(parent, str) or "/" in parent or "\\" in parent or not parent.endswith(".yaml"):
            raise ScenarioError(f"{path}: extends: expected the name of a .yaml file in the same folder")
        if _depth >= 4:
            raise ScenarioError(f"{path}: extends: chain deeper than 4 files")
        doc = _deep_merge(read_document(Path(path).parent / parent, _depth + 1), doc)
    return doc


MAX_YAML_NODES = 200_000
MAX_YAML_DEPTH = 40
#: libyaml's safe loader when PyYAML was built with it (the same safe constructors, in C)
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _check_yaml_shape(text: str, source: str) -> None:
    """Refuse alias bombs ("billion laughs"), very deep nesting and huge documents before
    building any Python object from them: the document's size is counted as if every alias
    were expanded (shared nodes memoised, so the count itself stays cheap)."""
    try:
        root = yaml.compose(text, Loader=_SAFE_LOADER)
    except yaml.YAMLError as e:
        raise ScenarioError(f"{source}: not valid YAML: {e}") from None
    if root is None:
        return
    memo: dict[int, int] = {}

    def expanded(node, depth: int) -> int:
        if depth > MAX_YAML_DEPTH:
            raise ScenarioError(f"{source}: YAML nested deeper than {MAX_YAML_DEPTH} levels")
        key = id(node)
        if key in memo:
            return memo[key]
        if isinstance(node, yaml.MappingNode):
            children = [c for kv in node.value for c in kv]
        elif isinstance(node, yaml.SequenceNode):
            children = node.value
        else:
            children = []
        n = 1
        for c in children:
            n += expanded(c, depth + 1)
            if n > MAX_YAML_NODES:
                raise ScenarioError(f"{source}: the YAML expands to more than {MAX_YAML_NODES} nodes "
                                    "(aliases counted expanded); refusing")
        memo[key] = n
        return n

    expanded(root, 1)


def _read_yaml(path: str | Path) -> dict:
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError as e:
        raise ScenarioError(f"{path}: cannot read ({e.strerror})") from None
    if size > MAX_FILE_BYTES:
        raise ScenarioError(f"{path}: file is {size} bytes; at most {MAX_FILE_BYTES}")
    text = p.read_text()
    _check_yaml_shape(text, str(path))
    try:
        doc = yaml.load(text, Loader=_SAFE_LOADER)  # a safe loader only
    except yaml.YAMLError as e:
        raise ScenarioError(f"{path}: not valid YAML: {e}") from None
    if not isinstance(doc, dict):
        raise ScenarioError(f"{path}: expected a mapping at the top level, got {type(doc).__name__}")
    return doc


def variant_document(doc: dict, variant: str | None) -> dict:
    """The document of one named variant (its overrides applied); ``None`` is the base."""
    if variant is None:
        return doc
    variants = doc.get("variants") or {}
    if variant not in variants:
        raise ScenarioError(f"variants: no variant {variant!r}; known: {sorted(variants)}")
    out = copy.deepcopy(doc)
    for path, value in variants[variant].items():
        try:
            current = get_path(out, path)
        except ScenarioError:
            current = None
        set_path(out, path, _deep_merge(current, value) if _mergeable(current, value) else copy.deepcopy(value))
    out["variants"] = {}
    return out


def validate(doc: dict, source: str = "scenario") -> Scenario:
    try:
        return Scenario.model_validate(doc)
    except ValidationError as e:
        raise ScenarioError(format_validation_error(e, source)) from None


def load_scenario(path: str | Path, overrides: dict[str, Any] | None = None) -> Scenario:
    doc = read_document(path)
    if overrides:
        doc = apply_overrides(doc, overrides, source=str(path))
    return validate(doc, str(path))


# ----------------------------------------------------------------------------- dotted paths


def _walk(doc: Any, parts: list[str], create: bool, full: str):
    cur = doc
    for i, part in enumerate(parts[:-1]):
        cur = _child(cur, part, create, ".".join(parts[: i + 1]), full)
    return cur


def _child(cur, part, create, at, full):
    if isinstance(cur, list):
        try:
            return cur[int(part)]
        except (ValueError, IndexError):
            raise ScenarioError(f"override {full}: {at}: no list item {part!r}") from None
    if isinstance(cur, dict):
        if part not in cur:
            if not create:
                raise ScenarioError(f"override {full}: {at}: no such field")
            cur[part] = {}
        return cur[part]
    raise ScenarioError(f"override {full}: {at}: cannot descend into a {type(cur).__name__}")


def get_path(doc: Any, path: str) -> Any:
    parts = path.split(".")
    parent = _walk(doc, parts, False, path)
    return _child(parent, parts[-1], False, path, path)


def set_path(doc: Any, path: str, value: Any) -> None:
    parts = path.split(".")
    if not all(parts):
        raise ScenarioError(f"override {path!r}: empty path segment")
    parent = _walk(doc, parts, True, path)
    last = parts[-1]
    if isinstance(parent, list):
        try:
            parent[int(last)] = value
        except (ValueError, IndexError):
            raise ScenarioError(f"override {path}: no list item {last!r}") from None
    elif isinstance(parent, dict):
        parent[last] = value
    else:
        raise ScenarioError(f"override {path}: cannot set a field of a {type(parent).__name__}")


def apply_overrides(doc: dict, overrides: dict[str, Any], source: str = "scenario") -> dict:
    doc = copy.deepcopy(doc)
    for path, value in overrides.items():
        set_path(doc, path, value)
    return doc


def parse_override(text: str) -> tuple[str, Any]:
    """``dotted.path=value`` with the value read as YAML (numbers, lists, booleans, strings)."""
    if "=" not in text:
        raise ScenarioError(f"--set {text!r}: expected dotted.path=value")
    path, raw = text.split("=", 1)
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError:
        raise ScenarioError(f"--set {text!r}: value is not valid YAML") from None
    return path.strip(), value


# ----------------------------------------------------------------------------- Monte Carlo


def _copy_along(doc: Any, path: str) -> Any:
    """``doc`` with fresh copies of the dicts and lists on ``path`` (dotted keys and list
    indices) and every other container shared, so that setting ``path`` in the result leaves
    ``doc`` unchanged."""
    top = copy.copy(doc)
    node = top
    for key in path.split(".")[:-1]:
        if isinstance(node, dict) and key in node:
            child = node[key]
        elif isinstance(node, list) and key.lstrip("-").isdigit() and -len(node) <= int(key) < len(node):
            key = int(key)
            child = node[key]
        else:
            return top  # an unknown path: set_path reports it
        if not isinstance(child, (dict, list)):
            return top
        node[key] = copy.copy(child)
        node = node[key]
    return top


def member_documents(doc: dict, members: int, seed: int, offset: int = 0) -> list[dict]:
    """Documents of members ``offset .. offset+members-1`` with the dispersions drawn from
    each member's own generator (so member i is the same alone or in a batch)."""
    from sim_core.math import quat_exp, quat_multiply, quat_normalize
    from sim_core.sensors.random_streams import member_generator

    raw = doc.get("dispersions") or []
    if not raw:
        return [doc] * members
    disp = []
    for k, d in enumerate(raw):
        try:
            disp.append(Dispersion.model_validate(d))
        except ValidationError as e:
            raise ScenarioError(format_validation_error(e, f"dispersions.{k}")) from None
    out = []
    for i in range(offset, offset + members):
        rng = member_generator(seed, i)
        m = doc
        for d in disp:  # a copy of the containers along each dispersed path; the rest is shared
            m = _copy_along(m, d.path)
        for k, d in enumerate(disp):
            base = get_path(m, d.path)
            arr = np.asarray(base, dtype=float)
            if d.distribution == "normal":
                new = arr + d.std * rng.standard_normal(arr.shape)
            elif d.distribution == "uniform":
                new = arr + rng.uniform(d.low, d.high, arr.shape)
            elif d.distribution == "grid":
                level = (i // d.stride) % d.count
                off = d.low + (d.high - d.low) * level / (d.count - 1)
                factor = np.ones(arr.shape) if d.scale is None else np.asarray(d.scale, dtype=float)
                if factor.shape != arr.shape:
                    raise ScenarioError(f"dispersions.{k}.scale: expected {arr.size} factors for {d.path}")
                new = arr + off * factor
            elif d.distribution == "quaternion_vector_uniform":
                if arr.shape != (4,):
                    raise ScenarioError(f"dispersions.{k}: quaternion_vector_uniform needs a quaternion at {d.path}")
                v = rng.uniform(d.low, d.high, 3)
                if v @ v > 1.0:
                    raise ScenarioError(f"dispersions.{k}: vector part beyond the unit ball; use |low|, |high| <= 0.57")
                new = np.concatenate([[np.sqrt(1.0 - v @ v)], v])
            else:
                if arr.shape != (4,):
                    raise ScenarioError(f"dispersions.{k}: rotation needs a quaternion at {d.path}")
                axis = rng.standard_normal(3)
                axis /= np.linalg.norm(axis)
                ang = np.deg2rad(d.std) * rng.standard_normal()
                new = quat_normalize(quat_multiply(arr, quat_exp(0.5 * ang * axis)))
            set_path(m, d.path, new.tolist() if new.ndim else float(new))
        out.append(m)
    return out
