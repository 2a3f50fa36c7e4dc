"""Where FIV appears in the multibody model, over speed and stave damping, against linear stability.

The study is :mod:`rotorbearing.studies.fiv_onset_map` (read it there); this script runs it, as
``rotorbearing run fiv-onset-map`` does. Options: ``python scenarios/fiv_onset_map.py --help``
(``--quick`` for a short run, ``--out DIR``; the default folder is ``results/`` under the
current directory).
"""

import sys

from rotorbearing.studies.fiv_onset_map import main

if __name__ == "__main__":
    sys.exit(main())
