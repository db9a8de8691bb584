"""``python -m parawalk``: the same command line as ``parawalk``."""

import sys

from parawalk.cli import main

sys.exit(main())
