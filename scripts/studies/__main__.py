"""`python3 -m studies [STUDY] [options]` with scripts/ on sys.path (cli.run)."""

import sys

from .cli import run

sys.exit(run())
