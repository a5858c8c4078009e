"""The lab server: FastAPI REST/WebSocket API, durable job queue in SQLite, worker
processes (or a Dask cluster) running sim_core, result files and share links."""
