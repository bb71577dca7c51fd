"""The paper's analyses (Fig. 5-7) reproduced and judged: figures and a Markdown report in out/study/."""

from leg_pin.cli.study import main

raise SystemExit(main())
