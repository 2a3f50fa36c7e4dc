"""Regime map of the reduced model over the modulation amplitude A and frequency w.

The study is :mod:`rotorbearing.studies.regime_map` (read it there); this script runs it, as
``rotorbearing run regime-map`` does. Options: ``python scenarios/regime_map.py --help``
(``--quick`` for a short run, ``--out DIR``; the default folder is ``results/`` under the
current directory).
"""

import sys

from rotorbearing.studies.regime_map import main

if __name__ == "__main__":
    sys.exit(main())
