"""Meshcat's zmq/websocket bridge with every socket on 127.0.0.1.

Private: run by :class:`leg_pin.viewer.live.LiveServer` as ``python -m leg_pin.viewer._server``.

meshcat 0.3.2's ``meshcat-server`` binds its zmq socket to 127.0.0.1 but its web server
(``tornado.web.Application.listen(port)`` without an address) to every interface. Here the
bridge's application listens on 127.0.0.1 only. With ``--parent-pid`` the server also exits when
that process is gone (the starter crashed or was killed), so no server outlives its starter.
"""

from __future__ import annotations

import argparse
import os

import tornado.ioloop
from meshcat.servers.zmqserver import ZMQWebSocketBridge

HOST = "127.0.0.1"
#: How often the parent is checked [ms].
PARENT_CHECK_MS = 500


class LoopbackBridge(ZMQWebSocketBridge):
    """meshcat's bridge whose zmq socket and web server both bind :data:`HOST`."""

    def __init__(self) -> None:
        super().__init__(zmq_url=None, host=HOST)

    def make_app(self):
        app = super().make_app()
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
