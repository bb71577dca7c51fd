"""Meshcat's zmq/websocket bridge with every socket on 127.0.0.1, serving the recording's page.

Private: run by :class:`leg_pin.viewer.live.LiveServer` as ``python -m leg_pin.viewer._server``.

meshcat 0.3.2's ``meshcat-server`` binds its zmq socket to 127.0.0.1 but its web server
(``tornado.web.Application.listen(port)`` without an address) to every interface. Here the
bridge's application listens on 127.0.0.1 only. Its page (``/static/``) is the one the client
gives with :data:`~._wire.PAGE_COMMAND` (the recording's title, caption and camera; meshcat's own
page until then); the bundle and the websocket are meshcat's. With ``--parent-pid`` the server
also exits when that process is gone (the starter crashed or was killed), so no server outlives
its starter.
"""

from __future__ import annotations

import argparse
import os

import tornado.ioloop
import tornado.web
from meshcat.servers.zmqserver import (
    VIEWER_HTML,
    VIEWER_ROOT,
    StaticFileHandlerNoCache,
    WebSocketHandler,
    ZMQWebSocketBridge,
)

from ._wire import LIVE_HOST as HOST
from ._wire import PAGE_COMMAND

#: How often the parent is checked [ms].
PARENT_CHECK_MS = 500


class PageHandler(tornado.web.RequestHandler):
    """``/static/``: the page the client gave, else meshcat's own, never cached."""

    def initialize(self, bridge: LoopbackBridge) -> None:
        self.bridge = bridge

    def get(self) -> None:
        self.set_header("Cache-Control", "no-store, no-cache, must-revalidate, max-age=0")
        self.set_header("Content-Type", "text/html; charset=utf-8")
        if self.bridge.page is None:
            with open(os.path.join(VIEWER_ROOT, VIEWER_HTML), "rb") as stream:
                self.write(stream.read())
        else:
            self.write(self.bridge.page)


class LoopbackBridge(ZMQWebSocketBridge):
    """meshcat's bridge whose zmq socket and web server both bind :data:`HOST`, with our page."""

    def __init__(self) -> None:
        self.page: bytes | None = None
        super().__init__(zmq_url=None, host=HOST)

    def handle_zmq(self, frames) -> None:
        if frames[0] == PAGE_COMMAND:
            if len(frames) != 2:
                self.zmq_socket.send(b"error: expected 2 frames")
                return
            self.page = bytes(frames[1])
            self.zmq_socket.send(b"ok")
            return
        super().handle_zmq(frames)

    def make_app(self):
        app = tornado.web.Application(
            [
                (r"/static/", PageHandler, {"bridge": self}),
                (
                    r"/static/(.*)",
                    StaticFileHandlerNoCache,
                    {"path": VIEWER_ROOT, "default_filename": VIEWER_HTML},
                ),
                (r"/", WebSocketHandler, {"bridge": self}),
            ]
        )
        listen = app.listen

        def listen_on_loopback(port, **kwargs):
            kwargs["address"] = HOST
            return listen(port, **kwargs)

        app.listen = listen_on_loopback
        return app


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument(
        "--parent-pid", type=int, default=None, help="exit when this process is gone"
    )
    args = parser.parse_args(argv)
    bridge = LoopbackBridge()
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    if args.parent_pid is not None:
        loop = tornado.ioloop.IOLoop.current()

        def check_parent() -> None:
            if os.getppid() != args.parent_pid:
                loop.stop()

        tornado.ioloop.PeriodicCallback(check_parent, PARENT_CHECK_MS).start()
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
