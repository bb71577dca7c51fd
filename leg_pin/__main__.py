"""``python -m leg_pin SUBCOMMAND ...``: the ``leg-pin`` command line.

Until the command line installs its own handlers (:mod:`leg_pin.cli._signals`), SIGINT, SIGTERM,
SIGHUP and SIGQUIT end the process at once with one line and 128 + the signal's number: nothing has
been written yet. A signal inherited as ignored stays ignored.
"""

import os
import signal
import sys

_WORDS = {
    signal.SIGINT: "interrupted",
    signal.SIGTERM: "terminated",
    signal.SIGHUP: "hung up",
    signal.SIGQUIT: "quit",
}


def _early_exit(signum, frame):
    sys.stderr.write(f"leg-pin: {_WORDS.get(signum, 'terminated')}\n")
    os._exit(128 + signum)


for _sig in _WORDS:
    if signal.getsignal(_sig) is not signal.SIG_IGN:  # an inherited ignored signal stays ignored
        signal.signal(_sig, _early_exit)

from leg_pin.cli import console_main  # noqa: E402 (after the handlers, so an early Ctrl-C is one line too)

console_main()
