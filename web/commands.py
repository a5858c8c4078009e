"""The commands of a live session, as one pydantic discriminated union on ``cmd``: the REST
route, the WebSocket and the session process all parse them here, so an invalid command
gets the same error (naming the field) wherever it comes from.

Commands: ``set`` (``path``, ``value``: any Simulation switch), ``play``, ``pause``,
``toggle``, ``step`` (``n``, 1-100000), ``reset``, ``speed`` (``value``, 0.1-100 times real
time), ``snapshot``, ``compare`` (``controller``: an option of the scenario, ``"main"`` for
the scenario's own law, or null to stop; ``gains``: gains of that law for the compare run),
``ensemble`` (``members``: 1-256 Monte Carlo members drawn from the scenario's dispersions,
0 or null to stop).

Starting and stopping a comparison or an ensemble are events of the session's timeline,
with paths under ``lab.`` (``lab.compare``, ``lab.ensemble``): they are not Simulation
switches, so :func:`split_events` sets them apart before a timeline is applied to a
Simulation, and the live session applies them itself at their times.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Optional, Union

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter, ValidationError, field_validator

from server.sharing import LAB_PREFIX, split_events  # noqa: F401  (the timeline's lab events)

MAX_MEMBERS = 256


class _Cmd(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Set(_Cmd):
    cmd: Literal["set"]
    path: str = Field(min_length=1, max_length=200)
    value: Any = None


class Play(_Cmd):
    cmd: Literal["play"]


class Pause(_Cmd):
    cmd: Literal["pause"]


class Toggle(_Cmd):
    cmd: Literal["toggle"]


class Step(_Cmd):
    cmd: Literal["step"]
    n: int = 1

    @field_validator("n")
    @classmethod
    def _n(cls, v: int) -> int:
        if not 1 <= v <= 100_000:
            raise ValueError("step: n must be 1..100000")
        return v


class Reset(_Cmd):
    cmd: Literal["reset"]


class Speed(_Cmd):
    cmd: Literal["speed"]
    value: float

    @field_validator("value")
    @classmethod
    def _range(cls, v: float) -> float:
        if not 0.1 <= v <= 100.0:
            raise ValueError("speed: expected 0.1 to 100 (times real time)")
        return v


class Snapshot(_Cmd):
    cmd: Literal["snapshot"]


class Compare(_Cmd):
    cmd: Literal["compare"]
    controller: Optional[str] = Field(description="controller option to compare with; null stops the comparison")
    gains: dict[str, Any] = Field(default={}, description="gains of that controller in the compare run")

    def event_value(self) -> Any:
        """The timeline value of this command: the option's name, or with gains a mapping."""
        if self.controller is None:
            return None
        return {"controller": self.controller, "gains": dict(self.gains)} if self.gains else self.controller


class Ensemble(_Cmd):
    cmd: Literal["ensemble"]
    members: Optional[int] = Field(description=f"Monte Carlo members (1-{MAX_MEMBERS}); 0 or null stops")

    @field_validator("members")
    @classmethod
    def _members(cls, v: Optional[int]) -> Optional[int]:
        if v is not None and not 0 <= v <= MAX_MEMBERS:
            raise ValueError(f"ensemble: members must be 0..{MAX_MEMBERS} (0 or null stops)")
        return v


Command = Annotated[Union[Set, Play, Pause, Toggle, Step, Reset, Speed, Snapshot, Compare, Ensemble],
                    Field(discriminator="cmd")]
NAMES = ("set", "play", "pause", "toggle", "step", "reset", "speed", "snapshot", "compare", "ensemble")
_adapter: TypeAdapter = TypeAdapter(Command)


class CommandError(ValueError):
    """An invalid command: ``field`` names the offending field (``"cmd"`` for the command)."""

    def __init__(self, message: str, field: str = "cmd"):
        super().__init__(message)
        self.field = field

    def reply(self) -> dict:
        return {"ok": False, "error": str(self), "field": self.field}


def parse_command(msg: Any) -> BaseModel:
    """The typed command of a JSON object, or a :class:`CommandError` naming the field."""
    if isinstance(msg, BaseModel):
        return msg
    if not isinstance(msg, dict):
        raise CommandError("expected a JSON object with a 'cmd' field")
    msg = {k: v for k, v in msg.items() if k != "id"}  # the pipe's reply id, not part of a command
    cmd = msg.get("cmd")
    if "cmd" not in msg:
        raise CommandError(f"cmd: missing; commands: {', '.join(NAMES)}")
    if cmd not in NAMES:
        raise CommandError(f"unknown command {cmd!r}; commands: {', '.join(NAMES)}")
    try:
        return _adapter.validate_python(msg)
    except ValidationError as e:
        err = e.errors()[0]
        loc = [str(x) for x in err["loc"][1:]]  # the first element is the union's tag
        field = ".".join(loc) or "cmd"
        text = err["msg"]
        if text.startswith("Value error, "):
            text = text[len("Value error, "):]
        if err["type"] == "missing":
            text = "required"
        elif err["type"] == "extra_forbidden":
            text = f"not a field of the {cmd!r} command"
        raise CommandError(f"{cmd}.{field}: {text}" if not text.startswith(f"{cmd}:") else text, field) from None


def lab_command(path: str, value: Any) -> BaseModel:
    """The command that a lab event of the timeline replays."""
    if path == "lab.compare":
        if isinstance(value, dict):
            return parse_command({"cmd": "compare", "controller": value.get("controller"),
                                  "gains": value.get("gains") or {}})
        return parse_command({"cmd": "compare", "controller": value})
    if path == "lab.ensemble":
        return parse_command({"cmd": "ensemble", "members": value})
    raise CommandError(f"unknown lab event {path!r}; lab events: lab.compare, lab.ensemble", "path")


def validate_lab_events(events: list, controllers: list[str], prefix: str = "events") -> list[dict]:
    """The errors (``{"path", "message"}``) of a timeline's lab events, for a 422."""
    errors = []
    for i, e in enumerate(events or []):
        path = str(e.get("path", ""))
        if not path.startswith(LAB_PREFIX):
            continue
        try:
            c = lab_command(path, e.get("value"))
            if isinstance(c, Compare) and c.controller is not None and c.controller not in controllers:
                raise CommandError(f"unknown controller {c.controller!r}; choices: {sorted(controllers)}", "controller")
        except CommandError as err:
            errors.append({"path": f"{prefix}.{i}", "message": str(err)})
    return errors
