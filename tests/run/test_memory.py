"""ddaframe.memory.keep_freed_memory: freed arrays are reused without new page faults.

Measured in a child process (the setting is process-wide), on the pattern of a step:
arrays of 0.5 to 3.5 MB (below the 4 MB from which numpy asks for huge pages) written,
freed and allocated again, eight times. The minor page faults of the last five rounds
are counted. With glibc's defaults the blocks above its mmap threshold come back as
fresh pages (measured 1,763 faults a round, 0.69 of the 2,563 pages); with the setting
the freed blocks are reused (measured 0). The bounds, a quarter and a tenth of the
pages, sit between the two.
"""
from __future__ import annotations

import json
import platform
import subprocess
import sys

SIZES = [3 * 2**20, 2 * 2**20 + 12345, 2**20, 2**19, 3 * 2**20 + 2**19]
PAGES = sum(SIZES) / 4096

PROBE = f"""
import json, resource, sys
import numpy as np
from ddaframe.memory import keep_freed_memory
applied = keep_freed_memory() if sys.argv[1] == "on" else False
def round_():
    arrays = [np.ones(s // 8) for s in {SIZES}]
    del arrays
for _ in range(3):
    round_()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(5):
    round_()
faults = (resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before) / 5
print(json.dumps({{"applied": applied, "faults": faults}}))
"""


def _probe(mode: str) -> dict:
    proc = subprocess.run([sys.executable, "-c", PROBE, mode], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.splitlines()[-1])


def test_freed_arrays_are_reused_without_page_faults():
    off, on = _probe("off"), _probe("on")
    if platform.libc_ver()[0] != "glibc":
        assert on["applied"] is False        # not glibc: nothing is changed
        return
    assert on["applied"] is True
    assert off["faults"] > PAGES / 4         # the defaults: fresh pages for the new arrays
    assert on["faults"] < PAGES / 10         # kept: the freed blocks again
