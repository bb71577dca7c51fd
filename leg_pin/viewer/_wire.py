"""What the live server (:mod:`._server`) and its client (:mod:`.live`) agree on."""

from __future__ import annotations

#: Loopback address every live-server socket binds to.
LIVE_HOST = "127.0.0.1"
#: zmq command (first frame) that gives the server the page it serves (second frame, UTF-8 HTML).
PAGE_COMMAND = b"leg_pin_page"
