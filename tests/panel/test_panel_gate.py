"""The panel's front door with real HTTP requests and WebSocket handshakes on loopback.

A guarded viser server (no panel behind it, so each test starts in a second) must let through
only requests that carry the start's token, and WebSockets only from the panel's own origin.
"""

from __future__ import annotations

import http.client
import socket

import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from teleop.panel_gate import Guard, guarded_server


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(params=["127.0.0.1", "0.0.0.0"])
def guarded(request):
    guard = Guard(host=request.param, alive=lambda: {"loop_age_s": 0.25})
    server = guarded_server(guard, host=request.param, port=_free_port())
    yield guard
    server.stop()


def _handshake(guard, *, origin: str | None, cookie: bool = True, host: str = "127.0.0.1", query: str = ""):
    """Open a WebSocket to ``host`` (whatever its name, on a connection to 127.0.0.1); the HTTP status of the handshake."""
    headers = {"Cookie": f"{guard.cookie}={guard.token}"} if cookie else {}
    sock = socket.create_connection(("127.0.0.1", guard.port), timeout=10)
    try:
        with connect(f"ws://{host}:{guard.port}/{query}", sock=sock, origin=origin, additional_headers=headers, open_timeout=10) as ws:
            return ws.response.status_code
    except InvalidStatus as exc:
        return exc.response.status_code
    finally:
        sock.close()


def test_websockets_need_the_token_and_the_panels_own_origin(guarded):
    own = f"http://127.0.0.1:{guarded.port}"
    assert _handshake(guarded, origin=own) == 101
    assert _handshake(guarded, origin=own, cookie=False, query=f"?token={guarded.token}") == 101
    assert _handshake(guarded, origin="http://evil.example") == 403
    assert _handshake(guarded, origin=f"http://127.0.0.1:{guarded.port + 1}") == 403  # another local site
    assert _handshake(guarded, origin=None) == 403
    assert _handshake(guarded, origin=own, cookie=False) == 403
    assert _handshake(guarded, origin=own, cookie=False, query="?token=guessed") == 403


def test_a_name_rebound_to_loopback_is_refused_on_a_loopback_panel(guarded):
    status = _handshake(guarded, origin=f"http://evil.example:{guarded.port}", host="evil.example")
    assert status == (403 if guarded.host == "127.0.0.1" else 101)  # beyond loopback, the token is the guard


def _get(guard, path: str, cookie: bool = False):
    conn = http.client.HTTPConnection("127.0.0.1", guard.port, timeout=10)
    conn.request("GET", path, headers={"Cookie": f"{guard.cookie}={guard.token}"} if cookie else {})
    response = conn.getresponse()
    return response.status, dict(response.getheaders()), response.read()


def test_the_page_needs_the_token_which_becomes_a_cookie(guarded):
    status, _, body = _get(guarded, "/")
    assert status == 403 and b"?token=" in body
    status, headers, _ = _get(guarded, f"/?token={guarded.token}")
    assert status == 302 and headers["Location"] == "/"
    assert headers["Set-Cookie"].startswith(f"{guarded.cookie}={guarded.token};") and "HttpOnly" in headers["Set-Cookie"]
    status, _, body = _get(guarded, "/", cookie=True)
    assert status == 200 and b'<script src="/hfa-panel.js"></script>' in body
    status, _, body = _get(guarded, "/hfa-alive", cookie=True)
    assert status == 200 and body == b'{"loop_age_s": 0.25}'
    assert _get(guarded, "/hfa-alive")[0] == 403
    assert guarded.url().startswith(f"http://127.0.0.1:{guarded.port}/?token=")
