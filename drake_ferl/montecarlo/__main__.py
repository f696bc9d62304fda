"""``python -m drake_ferl.montecarlo``: see ``drake_ferl.montecarlo.command``."""

import sys

from drake_ferl.montecarlo.command import main

sys.exit(main())
