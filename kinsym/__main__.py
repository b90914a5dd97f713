"""``python -m kinsym`` runs the same CLI as ``kinsym``."""

import sys

from kinsym.cli import main

sys.exit(main())
