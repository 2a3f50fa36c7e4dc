"""The signal the rig measured: horizontal bearing-housing acceleration at 87 rpm, both loads.

The study is :mod:`rotorbearing.studies.rig_signal` (read it there); this script runs it, as
``rotorbearing run rig-signal`` does. Options: ``python scenarios/rig_signal.py --help``
(``--quick`` for a short run, ``--out DIR``; the default folder is ``results/`` under the
current directory).
"""

import sys

from rotorbearing.studies.rig_signal import main

if __name__ == "__main__":
    sys.exit(main())
