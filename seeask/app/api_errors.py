"""The HTTP API's one error shape, ``{"error": message}``, and what each status means, for OpenAPI."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel


class ErrorOut(BaseModel):
    error: str


ERROR_MEANINGS = {
    400: "bad input (a scene, text or option that is wrong, named in the message)",
    404: "no such session (it may have expired)",
    409: "the turn lost too many races with other requests on this session",
    413: "the body or the image is too large",
    415: "an image format that is not accepted",
    422: "a malformed request body, or an Idempotency-Key reused for another request",
    429: "too many live sessions",
    503: "perception weights missing, or the server busy (then with Retry-After)",
}


def errors(*codes: int) -> dict[int | str, dict[str, Any]]:
    """OpenAPI entries for the errors a route can answer with, all in the one {"error": ...} shape."""
    return {code: {"model": ErrorOut, "description": ERROR_MEANINGS[code]} for code in (*codes, 422)}
