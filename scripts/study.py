"""The paper's analyses (Fig. 5-7) reproduced and judged: figures and Markdown report in out/study/.

The same as ``leg-pin study`` (``python -m leg_pin study``); ``--help`` lists the options.
"""

import sys

from leg_pin.cli import console_main

console_main(["study", *sys.argv[1:]])
