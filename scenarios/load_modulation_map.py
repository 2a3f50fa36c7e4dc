"""Normal-load modulation of the nonlinear stave: where it suppresses or promotes FIV.

The study is :mod:`rotorbearing.studies.load_modulation_map` (read it there); this script runs it, as
``rotorbearing run load-modulation-map`` does. Options: ``python scenarios/load_modulation_map.py --help``
(``--quick`` for a short run, ``--out DIR``; the default folder is ``results/`` under the
current directory).
"""

import sys

from rotorbearing.studies.load_modulation_map import main

if __name__ == "__main__":
    sys.exit(main())
