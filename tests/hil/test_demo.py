"""`make demo`, the main job, end to end: tools/demo against three real cdra-sim processes in a
network namespace of its own, through the cdra CLI, as a user runs it."""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

import pytest
from hil_support import netns_unavailable_reason

DEMO = Path(__file__).resolve().parents[2] / "tools" / "demo"


def test_the_demo_drives_the_simulated_arm() -> None:
    reason = netns_unavailable_reason()
    if reason or not os.environ.get("CDRA_SIM"):
        pytest.skip(reason or "CDRA_SIM (the cdra-sim of this build) is not set")
    r = subprocess.run(
        [str(DEMO), "--interface", "udp_multicast"], capture_output=True, text=True, timeout=120, check=False
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.rstrip().endswith("demo: done")
    # Every module answered, none faulted while the host only looked.
    assert len(re.findall(r"switch on disabled\s+-", r.stdout)) == 3, r.stdout
    # The shoulder and the elbow reached their targets (cdra move's default tolerance, 0.01 rad).
    errors = [float(e) for e in re.findall(r"\(max error ([0-9.]+)\)", r.stdout)]
    assert len(errors) == 2 and max(errors) < 0.01, r.stdout
    assert r.stdout.count(": stopped;") == 3, r.stdout  # and every sim was stopped again


def test_the_demo_refuses_a_bad_argument() -> None:
    r = subprocess.run([str(DEMO), "--interface", "kvaser"], capture_output=True, text=True, check=False)
    assert r.returncode == 2
    assert r.stderr.strip() == "demo: --interface must be socketcan or udp_multicast, not 'kvaser'"
