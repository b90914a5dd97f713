"""Run a command, record its wall time in build/walltimes.json, pass its exit code.

Used by the Makefile so that `make bench` can quote the latest wall time of
`make test` and `make reproduce` (benchmark case h) without re-running them.
"""

from __future__ import annotations

import datetime as dt
import json
import subprocess
import sys
import time
from pathlib import Path


def main(argv: list[str]) -> int:
    if len(argv) < 3 or argv[1] != "--":
        print("usage: timed.py NAME -- COMMAND...", file=sys.stderr)
        return 2
    name, cmd = argv[0], argv[2:]
    t0 = time.perf_counter()
    code = subprocess.call(cmd)
    wall = time.perf_counter() - t0
    path = Path("build") / "walltimes.json"
    path.parent.mkdir(exist_ok=True)
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        data = {}
    data[name] = {"wall_s": round(wall, 2), "exit_code": code,
                  "finished": dt.datetime.now(dt.UTC).isoformat(timespec="seconds")}
    path.write_text(json.dumps(data, indent=2))
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
