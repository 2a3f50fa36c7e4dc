"""Does the 0.2 MPa load compress the linearly unstable speed range anywhere in the plausible parameter space?

The study is :mod:`rotorbearing.studies.plausible_space` (read it there); this script runs it, as
``rotorbearing run plausible-space`` does. Options: ``python scenarios/plausible_space.py --help``
(``--quick`` for a short run, ``--out DIR``; the default folder is ``results/`` under the
current directory).
"""

import sys

from rotorbearing.studies.plausible_space import main

if __name__ == "__main__":
    sys.exit(main())
