"""The panel's front door: a per-start token and an origin check on every request, and the panel's own page script.

viser 1.1 accepts a WebSocket from any page the user's browser has open, and has no hook to
refuse one. Its server is built on ``websockets.asyncio.server.serve``, whose ``process_request``
sees every request before the handshake; :func:`guarded_server` wraps the one viser passes, for
the one call made while the ``ViserServer`` is built, and fails closed if that call never came.
What the guard lets through, as Jupyter does:

- every request carries the start's token, as ``?token=`` (answered with a cookie and a redirect
  to the same address without it) or as that cookie;
- a WebSocket also needs an ``Origin`` equal to the address it was sent to (its ``Host``), and on
  loopback that address must be a loopback name, so another site (or a DNS name rebound to
  127.0.0.1) cannot open one even with the cookie.

The guard also serves ``/hfa-panel.js`` (loaded by viser's page, see :data:`PAGE_SCRIPT`) and
``/hfa-alive``, which tells that script how long ago the control loop last went round.
"""

from __future__ import annotations

import contextlib
import gzip
import hmac
import io
import http
import json
import secrets
import threading
from http.cookies import CookieError, SimpleCookie
from pathlib import Path
from typing import Callable
from urllib.parse import parse_qsl, urlencode, urlsplit

from websockets.datastructures import Headers, MultipleValuesError
from websockets.http11 import Response

from teleop.errors import Error

LOOPBACK = ("127.0.0.1", "localhost", "::1")
SCRIPT_PATH, ALIVE_PATH = "/hfa-panel.js", "/hfa-alive"
PAGE_SCRIPT = (Path(__file__).with_name("panel_page.js")).read_text(encoding="utf-8")
"""The panel's script in viser's page: it says when the server stops, and keeps the hotkeys live."""


class GuardError(Error):
    """The panel's handshake guard could not be put in front of viser."""


def _hostname(host_header: str) -> str:
    return (urlsplit(f"//{host_header}").hostname or "").lower()


class Guard:
    """The checks and the panel's own answers, for a server bound to ``host``.

    Args:
        host: The address the panel listens on (loopback names are checked as such).
        alive: Returns the control loop's state for ``/hfa-alive`` (a JSON-able dict).
        token: The start's token (a new random one if not given).
    """

    def __init__(self, *, host: str, alive: Callable[[], dict], token: str | None = None) -> None:
        self.host, self.alive = host, alive
        self.token = token or secrets.token_urlsafe(24)
        self.port: int | None = None
        self._page: dict[bool, bytes] = {}

    @property
    def cookie(self) -> str:
        """Cookie names ignore the port: one panel's cookie per port, so two panels do not log each other out."""
        return f"hfa-panel-token-{self.port}"

    def url(self, host: str | None = None) -> str:
        """The address to open, token included (the one to print)."""
        host = host or ("127.0.0.1" if self.host in ("0.0.0.0", "::", "") else self.host)
        return f"http://{f'[{host}]' if ':' in host else host}:{self.port}/?token={self.token}"

    def _has_token(self, query: dict, headers) -> bool:
        given = query.get("token")
        if given is None:
            try:
                morsel = SimpleCookie(headers.get("Cookie", "")).get(self.cookie)
            except CookieError:
                morsel = None
            given = morsel.value if morsel is not None else None
        return given is not None and hmac.compare_digest(given.encode(), self.token.encode())

    def refusal(self, path: str, headers) -> str | None:
        """Why a request is refused, or None when it may go on."""
        query = dict(parse_qsl(urlsplit(path).query))
        if not self._has_token(query, headers):
            return "no valid token: open the address that hfa panel printed when it started (it ends in ?token=...)"
        if headers.get("Upgrade", "").lower() != "websocket":
            return None
        host, origin = headers.get("Host", ""), headers.get("Origin")
        if origin is None or urlsplit(origin).netloc.lower() != host.lower() or urlsplit(origin).scheme not in ("http", "https"):
            return f"WebSocket refused: origin {origin!r} is not this panel ({host})"
        if self.host in LOOPBACK and _hostname(host) not in LOOPBACK:
            return f"WebSocket refused: {host!r} is not a loopback address, and this panel listens on loopback only"
        return None

    def process_request(self, inner, connection, request):
        """``process_request`` in front of viser's: refuse, redirect, answer our paths, or pass on."""
        path, headers = request.path, request.headers
        try:
            reason = self.refusal(path, headers)
        except MultipleValuesError as exc:
            reason = f"the {exc} header is repeated"
        if reason is not None:
            return _response(http.HTTPStatus.FORBIDDEN, (reason + "\n").encode(), "text/plain; charset=utf-8")
        parts = urlsplit(path)
        query = parse_qsl(parts.query)
        page = parts.path in ("/", "/index.html") and headers.get("Upgrade", "").lower() != "websocket"
        if page and any(k == "token" for k, _ in query):  # keep the token out of the address bar and the history
            rest = urlencode([(k, v) for k, v in query if k != "token"])
            return _response(http.HTTPStatus.FOUND, b"", "text/plain", Location=parts.path + (f"?{rest}" if rest else ""),
                             **{"Set-Cookie": f"{self.cookie}={self.token}; Path=/; HttpOnly; SameSite=Strict"})
        if parts.path == ALIVE_PATH:
            return _response(http.HTTPStatus.OK, json.dumps(self.alive()).encode(), "application/json")
        if parts.path == SCRIPT_PATH:
            return _response(http.HTTPStatus.OK, PAGE_SCRIPT.encode(), "application/javascript")
        if page:
            return self._index(inner, connection, request)
        return inner(connection, request)

    def _index(self, inner, connection, request):
        """viser's page with the panel's script loaded first (before viser's own)."""
        gz = "gzip" in request.headers.get("Accept-Encoding", "")
        if gz not in self._page:
            page = inner(connection, request)
            body = gzip.decompress(page.body) if page.headers.get("Content-Encoding") == "gzip" else page.body
            body = body.replace(b"<head>", f'<head><script src="{SCRIPT_PATH}"></script>'.encode(), 1)
            self._page[gz] = gzip.compress(body) if gz else body
        extra = {"Content-Encoding": "gzip"} if gz else {}
        return _response(http.HTTPStatus.OK, self._page[gz], "text/html; charset=utf-8", **extra)


def _response(status: http.HTTPStatus, body: bytes, mime: str, **headers: str) -> Response:
    fields = Headers({"Content-Type": mime, "Content-Length": str(len(body)), "Cache-Control": "no-store", **headers})
    return Response(status.value, status.phrase, fields, body)


_patching = threading.Lock()


def guarded_server(guard: Guard, *, host: str, port: int):
    """A ``viser.ViserServer`` on ``host:port`` whose every request goes through ``guard`` first."""
    import viser
    import websockets.asyncio.server as ws_server

    original, installed = ws_server.serve, []

    def serve(*args, **kwargs):
        inner = kwargs.get("process_request") or (lambda connection, request: None)
        kwargs["process_request"] = lambda connection, request: guard.process_request(inner, connection, request)
        installed.append(True)
        return original(*args, **kwargs)

    with _patching:
        ws_server.serve = serve
        try:
            with contextlib.redirect_stdout(io.StringIO()):  # viser's banner gives the address without the token
                server = viser.ViserServer(host=host, port=port, verbose=False)
        finally:
            ws_server.serve = original
    if not installed:
        server.stop()
        raise GuardError(f"viser {viser.__version__} did not start its server through websockets.asyncio.server.serve; "
                         "the panel will not serve without its token and origin checks")
    guard.port = server.get_port()
    return server
