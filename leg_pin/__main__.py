"""``python -m leg_pin SUBCOMMAND ...``: the ``leg-pin`` command line.

Until the command line installs its own handlers (:mod:`leg_pin.cli._signals`), SIGINT and SIGTERM
end the process at once with one line and 128 + the signal's number: nothing has been written yet.
"""

import os
import signal
import sys


def _early_exit(signum, frame):
    sys.stderr.write(f"leg-pin: {'interrupted' if signum == signal.SIGINT else 'terminated'}\n")
    os._exit(128 + signum)


for _sig in (signal.SIGINT, signal.SIGTERM):
    signal.signal(_sig, _early_exit)

from leg_pin.cli import console_main  # noqa: E402 (after the handlers, so an early Ctrl-C is one line too)

console_main()
