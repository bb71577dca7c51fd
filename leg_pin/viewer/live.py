"""A recording shown live from a meshcat server bound to 127.0.0.1, in its own process group.

The server's page is the recording's (:meth:`~leg_pin.viewer.recording.Recording.live_html`):
the title, caption and camera of its self-contained HTML page, the scene sent to the server. The
server is stopped (process group) when the ``with`` block ends, also on errors; it also exits
by itself if the process that started it dies.
"""

from __future__ import annotations

import os
import queue
import signal
import subprocess
import sys
import tempfile
import threading
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import ViewerError
from . import _scene as scene
from ._wire import LIVE_HOST, PAGE_COMMAND
from .recording import Recording

if TYPE_CHECKING:
    import zmq


class LiveServer:
    """A meshcat server on 127.0.0.1 in its own process group, stopped by :meth:`stop` / ``with``.

    Usage::

        with LiveServer() as server:
            server.show(recording)
            print(server.web_url)
            ...  # keep serving
        # the server process (and its group) is gone here, also after an exception

    Attributes:
        startup_timeout_s: How long to wait for the server to report its URLs [s].
        reply_timeout_s: How long to wait for each command's acknowledgement [s].
    """

    def __init__(self, startup_timeout_s: float = 30.0, reply_timeout_s: float = 10.0):
        """A server not yet started.

        Args:
            startup_timeout_s: How long to wait for the server to report its URLs [s].
            reply_timeout_s: How long to wait for each command's acknowledgement [s].
        """
        self.startup_timeout_s = startup_timeout_s
        self.reply_timeout_s = reply_timeout_s
        self._proc: subprocess.Popen | None = None
        self._drain: threading.Thread | None = None
        self._context: zmq.Context | None = None
        self._socket: zmq.Socket | None = None
        self.zmq_url: str | None = None
        self.web_url: str | None = None

    @property
    def pid(self) -> int | None:
        """Process id of the server (also its process-group id), None before :meth:`start`."""
        return None if self._proc is None else self._proc.pid

    def __enter__(self) -> LiveServer:
        """Start the server (see :meth:`start`)."""
        self.start()
        return self

    def __exit__(self, *exc_info) -> None:
        """Stop the server, also when the block raised (see :meth:`stop`)."""
        self.stop()

    def start(self) -> None:
        """Start the server and connect to it.

        Raises:
            ViewerError: The server did not start or report loopback URLs in time (it is stopped).
        """
        import zmq

        package_root = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH")) if p)
        stderr = tempfile.TemporaryFile()
        self._proc = subprocess.Popen(
            [
                sys.executable,
                "-u",
                "-m",
                "leg_pin.viewer._server",
                "--parent-pid",
                str(os.getpid()),
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=stderr,
            env=env,
            start_new_session=True,
        )
        try:
            lines: queue.Queue = queue.Queue()

            def drain(stream) -> None:  # keep the pipe empty for the server's whole life
                for raw in iter(stream.readline, b""):
                    lines.put(raw.decode("utf-8", "replace").strip())
                lines.put(None)

            self._drain = threading.Thread(target=drain, args=(self._proc.stdout,), daemon=True)
            self._drain.start()
            urls: dict[str, str] = {}
            while len(urls) < 2:
                try:
                    line = lines.get(timeout=self.startup_timeout_s)
                except queue.Empty:
                    raise ViewerError(
                        f"meshcat server did not start within {self.startup_timeout_s:g} s"
                    ) from None
                if line is None:
                    stderr.seek(0)
                    tail = " ".join(stderr.read().decode("utf-8", "replace").split()[-30:])
                    raise ViewerError(f"meshcat server exited during start-up: {tail}")
                key, _, value = line.partition("=")
                if key in ("zmq_url", "web_url"):
                    urls[key] = value
            for key, value in urls.items():
                if f"//{LIVE_HOST}:" not in value:
                    raise ViewerError(f"meshcat server reported {key} {value}, not on {LIVE_HOST}")
            self.zmq_url, self.web_url = urls["zmq_url"], urls["web_url"]
            self._context = zmq.Context()
            self._socket = self._context.socket(zmq.REQ)
            self._socket.setsockopt(zmq.LINGER, 0)
            self._socket.setsockopt(zmq.RCVTIMEO, int(1000 * self.reply_timeout_s))
            self._socket.setsockopt(zmq.SNDTIMEO, int(1000 * self.reply_timeout_s))
            self._socket.connect(self.zmq_url)
        except BaseException:
            self.stop()
            raise
        finally:
            stderr.close()

    def send(self, command: dict) -> None:
        """Send one lowered meshcat command and wait for the server's acknowledgement.

        Args:
            command: A lowered meshcat command (``type``, ``path`` and its data).

        Raises:
            ViewerError: The server is not running, did not answer in time or refused it.
        """
        self._request(
            [command["type"].encode("utf-8"), command["path"].encode("utf-8"), scene.pack(command)],
            f"a {command['type']} command",
        )

    def show(self, recording: Recording) -> None:
        """Serve a recording: its page (:meth:`~.Recording.live_html`), then its scene.

        The page at :attr:`web_url` opens as the recording's self-contained page does: same title,
        caption, camera (position, orbit target, field of view: in the page itself, so they are
        set before the scene arrives) and, for a following camera, the same target following the
        animated point.

        Args:
            recording: The recording to show.

        Raises:
            ViewerError: The server is not running, did not answer in time or refused a command.
        """
        self._request([PAGE_COMMAND, recording.live_html().encode("utf-8")], "the page")
        for command in recording.scene_commands:
            self.send(command)

    def _request(self, frames: list[bytes], what: str) -> None:
        """Send one multipart request and wait for the server's ``ok``.

        Args:
            frames: The request's frames.
            what: What is sent, for the error message.
        """
        import zmq

        if self._socket is None:
            raise ViewerError("the live server is not running")
        try:
            self._socket.send_multipart(frames)
            reply = self._socket.recv()
        except zmq.Again:
            raise ViewerError(
                f"meshcat server did not answer within {self.reply_timeout_s:g} s"
            ) from None
        if reply != b"ok":
            raise ViewerError(f"meshcat server refused {what}: {reply!r}")

    def stop(self) -> None:
        """Close the connection and terminate the server's process group (SIGTERM, then SIGKILL)."""
        if self._socket is not None:
            self._socket.close(0)
            self._socket = None
        if self._context is not None:
            self._context.term()
            self._context = None
        proc, self._proc = self._proc, None
        if proc is None:
            return
        try:
            if proc.poll() is None:
                try:
                    os.killpg(proc.pid, signal.SIGTERM)
                    proc.wait(timeout=5.0)
                except subprocess.TimeoutExpired:
                    os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait()
                except ProcessLookupError:
                    proc.wait()
        finally:
            drain, self._drain = self._drain, None
            if drain is not None:
                drain.join(timeout=5.0)  # the pipe reaches end-of-file once the server is gone
            if proc.stdout is not None and (drain is None or not drain.is_alive()):
                proc.stdout.close()
