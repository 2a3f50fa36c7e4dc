"""Zero load against 0.2 MPa over speed, and the multibody model against the reduced model.

The study is :mod:`rotorbearing.studies.load_comparison` (read it there); this script runs it, as
``rotorbearing run load-comparison`` does. Options: ``python scenarios/load_comparison.py --help``
(``--quick`` for a short run, ``--out DIR``; the default folder is ``results/`` under the
current directory).
"""

import sys

from rotorbearing.studies.load_comparison import main

if __name__ == "__main__":
    sys.exit(main())
