"""``python -m drake_ferl.sweep``: see ``drake_ferl.sweep.command``."""

import sys

from drake_ferl.sweep.command import main

sys.exit(main())
