"""Pydantic models of the REST API (the scenario itself is sim_core's Scenario)."""

from __future__ import annotations

from typing import Any, Literal, Optional, Union

from pydantic import BaseModel, Field

JobState = Literal["queued", "running", "done", "failed", "cancelled", "diverged"]


class FieldError(BaseModel):
    path: str = Field(description="dotted path of the offending field")
    message: str


class ErrorResponse(BaseModel):
    detail: Union[str, list[FieldError]]


class JobRequest(BaseModel):
    model_config = {"extra": "forbid"}

    scenario: Union[str, dict[str, Any]] = Field(description="a bundled scenario id, or an inline scenario document")
    variant: Optional[str] = Field(default=None, description="one of the scenario's named variants")
    overrides: dict[str, Any] = Field(default={}, description="dotted path -> value, applied before validation")
    members: int = Field(default=1, ge=1, description="Monte Carlo members per sweep point (dispersions apply when > 1)")
    seed: Optional[int] = Field(default=None, ge=0, lt=2**63)
    sweep: dict[str, list[Any]] = Field(default={}, description="dotted path -> values; the cross product runs as one job")
    record: Optional[list[str]] = Field(default=None, description="signals to keep (default: states, actuator output, metric signals)")


class JobAccepted(BaseModel):
    id: str
    status: JobState
    url: str


class JobInfo(BaseModel):
    id: str
    scenario: str
    status: JobState
    progress: float
    created: float
    started: Optional[float]
    finished: Optional[float]
    error: Optional[str]
    members: int
    sweep_points: int
    chunks: int
    workers: list[int] = Field(default=[], description="pids of the worker processes running its chunks now")
    result_sha256: Optional[str] = None


class ShareRequest(BaseModel):
    model_config = {"extra": "forbid"}

    scenario: Union[str, dict[str, Any]]
    variant: Optional[str] = None
    overrides: dict[str, Any] = {}
    seed: Optional[int] = Field(default=None, ge=0, lt=2**63)
    events: list[dict[str, Any]] = Field(default=[], description="event timeline: {t, path, value}")


class ShareAccepted(BaseModel):
    id: str
    url: str


class ScenarioSummary(BaseModel):
    id: str
    name: str
    description: str
    plant: str
    variants: list[str]
    claims: int


class ValidationOK(BaseModel):
    valid: bool = True
    name: str
