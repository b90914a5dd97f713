"""``make reproduce``: execute every notebook, write build/REPORT.md and .html.

Thin wrapper around :func:`kinsym.report.reproduce.main` (exit 0 on success,
1 if a notebook or the report fails, 2 on bad arguments).
"""

import sys

from kinsym.report.reproduce import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
