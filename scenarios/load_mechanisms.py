"""Which mechanism could make the 0.2 MPa load compress the FIV speed range: the hypotheses, case by case.

The study is :mod:`rotorbearing.studies.load_mechanisms` (read it there); this script runs it, as
``rotorbearing run load-mechanisms`` does. Options: ``python scenarios/load_mechanisms.py --help``
(``--quick`` for a short run, ``--out DIR``; the default folder is ``results/`` under the
current directory).
"""

import sys

from rotorbearing.studies.load_mechanisms import main

if __name__ == "__main__":
    sys.exit(main())
