"""1000 loads and simulations: the process does not grow by 512 KiB (everything the C
library allocates is freed with the Python objects)."""
import gc
import os

import rootless
from conftest import problem


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def once():
    # 101 rows x 48 columns (39 KiB) per run: 900 leaked runs would be 34 MiB;
    # 900 leaked problems (1.5 KiB each) grow it by 1.4 MiB, nothing leaked by 0
    p = rootless.load(problem("turn.yaml"),
                      set={"simulation.duration": 0.1, "simulation.output_step": 0.001})
    tr = p.simulate()
    assert len(tr) == 101


def test_no_growth():
    for _ in range(100):  # warm up: allocator pools, cffi's type cache
        once()
    gc.collect()
    before = rss_kib()
    for _ in range(900):
        once()
    gc.collect()
    grown = rss_kib() - before
    assert grown < 512, f"grew by {grown} KiB over 900 loads and simulations"
