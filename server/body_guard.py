"""Every HTTP request body is read, and bounded, before the app sees it.

* Size: the bytes are counted as they arrive, whatever ``Content-Length`` says or whether
  the body comes ``Transfer-Encoding: chunked``; past the limit the answer is 413 and the
  app never runs (nothing is written).
* Numbers: a JSON body with ``NaN`` or ``±Infinity`` anywhere is a 422 naming the field
  (:mod:`server.finite_json`); malformed JSON is left to the app, which names the problem.

The body (at most the limit, 2 MB by default) is then handed to the app unchanged."""

from __future__ import annotations

import json

from server.finite_json import NonFiniteNumber, loads_finite


async def _reply(send, status: int, detail) -> None:
    body = json.dumps({"detail": detail}).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode()),
                            (b"connection", b"close")]})
    await send({"type": "http.response.body", "body": body})


class BodyGuard:
    def __init__(self, app, limit: int):
        self.app, self.limit = app, limit

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        headers = dict(scope.get("headers") or [])
        declared = headers.get(b"content-length", b"")
        if declared.isdigit() and int(declared) > self.limit:
            return await _reply(send, 413, f"request body is {int(declared)} bytes; at most {self.limit}")
        body = bytearray()
        while True:
            msg = await receive()
            if msg["type"] == "http.disconnect":
                return
            body += msg.get("body", b"")
            if len(body) > self.limit:
                return await _reply(send, 413, f"request body is over {self.limit} bytes; at most {self.limit}")
            if not msg.get("more_body", False):
                break
        if body and headers.get(b"content-type", b"").split(b";")[0].strip() == b"application/json":
            try:
                loads_finite(bytes(body))
            except NonFiniteNumber as e:
                return await _reply(send, 422, [{"path": e.path or "body", "message": str(e)}])
            except RecursionError:
                return await _reply(send, 422, [{"path": "body", "message": "JSON nested too deeply"}])
            except ValueError:
                pass
        replayed = False

        async def replay():
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": bytes(body), "more_body": False}
            return await receive()

        await self.app(scope, replay, send)
