"""Study: the paper's four reduced-model cases (section 3.2, Figs 6-9), checked one by one.

The study is :mod:`rotorbearing.studies.paper_reduced` (read it there); this script runs it, as
``rotorbearing run paper-reduced`` does. Options: ``python scenarios/paper_reduced_cases.py --help``
(``--quick`` for a short run, ``--out DIR``; the default folder is ``results/`` under the
current directory).
"""

import sys

from rotorbearing.studies.paper_reduced import main

if __name__ == "__main__":
    sys.exit(main())
