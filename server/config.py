"""Server settings, with the embedded defaults: a SQLite file and result files under the
data directory, one local worker process per core, loopback only."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

from pydantic import BaseModel, Field


class Limits(BaseModel):
    max_members: int = Field(default=100_000, description="members per sweep point")
    max_steps: int = Field(default=10_000_000, description="integration steps per member")
    max_member_steps: float = Field(default=2e10, description="members × sweep points × steps per job")
    max_sweep_points: int = 1_000
    max_body_bytes: int = 2_000_000
    max_queued_jobs: int = 1_000
    max_record_bytes: float = Field(default=4e9, description="recorded signals per job (members × samples × signals)")
    max_response_bytes: float = Field(default=256e6, description="bytes of one result response")


class ServerConfig(BaseModel):
    data_dir: Path = Path("lab-data")
    workers: int = Field(default_factory=lambda: os.cpu_count() or 1, ge=1)
    dask_address: Optional[str] = None
    chunk_members: int = Field(default=2_000, ge=1, description="members per chunk at most")
    max_attempts: int = Field(default=2, ge=1, description="runs of a chunk before its job fails (2 = retry once)")
    cors_origins: list[str] = Field(default=[], description="origins allowed by CORS (none: closed)")
    limits: Limits = Limits()

    @property
    def db_path(self) -> Path:
        return self.data_dir / "lab.sqlite"

    @property
    def jobs_dir(self) -> Path:
        return self.data_dir / "jobs"
