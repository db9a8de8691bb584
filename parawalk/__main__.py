"""``python -m parawalk``: the same command line as ``parawalk``."""

import sys

from parawalk.cli import main

if __name__ == "__main__":
    sys.exit(main())
