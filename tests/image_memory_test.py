#!/usr/bin/env python3
"""image_memory_test.py SHOT MESH: the memory estimate that refuses images too large for the
machine (app/offscreen_osmesa.cpp image_memory_bytes, printed by --stats as
image_estimate_mib) is not below what meshlit-shot really takes. The peak resident memory
(wait4's ru_maxrss) of a 2000x2000 render, less that of a 64x48 one, must be at most the
estimate's difference, and more than half of it (an estimate far above the truth would refuse
images that fit). It was 20 bytes a pixel; the peak is about 46 (70 with multisampling)."""
import json
import os
import subprocess
import sys
import tempfile

shot, mesh = sys.argv[1], sys.argv[2]


def run(size, samples, out):
    """Peak RSS in bytes and the estimate in bytes of one meshlit-shot run."""
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    p = subprocess.Popen([shot, mesh, "--size", size, "--samples", str(samples), "--stats",
                          "-o", out], stdout=subprocess.PIPE, env=env)
    text = p.stdout.read()
    _, status, usage = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit(f"meshlit-shot --size {size} --samples {samples} exited {p.returncode}")
    stats = json.loads(text)
    return usage.ru_maxrss * 1024, stats["image_estimate_mib"] * 2**20


failed = False
with tempfile.TemporaryDirectory() as d:
    for samples in (0, 4):
        small_rss, small_est = run("64x48", samples, os.path.join(d, "small.png"))
        big_rss, big_est = run("2000x2000", samples, os.path.join(d, "big.png"))
        used, estimated = big_rss - small_rss, big_est - small_est
        pixels = 2000 * 2000 - 64 * 48
        line = (f"samples {samples}: peak {big_rss / 2**20:.0f} MiB, {used / pixels:.1f} bytes a "
                f"pixel more than 64x48; estimate {estimated / pixels:.1f}")
        ok = 0.5 * estimated < used <= estimated
        print(("ok: " if ok else "FAIL: ") + line)
        failed = failed or not ok
sys.exit(1 if failed else 0)
