"""The control laws of the position modes (thesis §5.3.1) in the real firmware: the hybrid law is
the default (0x2070 sub 2 = 0, with the EDS default loop gains, docs/control.md), and a module moved
by `cdra.bus.move_node` reaches its target on the sim's true plant, keeps n of its cables on position
(0x2204, bit i for cable i + 1) with N_force well conditioned (0x2205), and every cable stays taut;
the all-position law, chosen over the bus (0x2070 sub 2 = 1), reaches it with every cable on
position and no conditioning to report."""

from __future__ import annotations

import numpy as np
import pytest
from hil_support import STATS, Host, Sims

import cdra.bus

pytestmark = pytest.mark.plant

# node: (target joint angles, degrees of freedom)
MOVES = {2: [0.4], 1: [0.2, 0.3, 0.1]}
HYBRID, ALL_POSITION = 0, 1  # 0x2070 sub 2
CABLES = {1: 6, 2: 2}


@pytest.mark.parametrize("law", [HYBRID, ALL_POSITION])
@pytest.mark.parametrize("node_id", sorted(MOVES))
def test_each_law_reaches_the_target(clean: Host, sims: Sims, node_id: int, law: int) -> None:
    h, t = clean, clean.transport
    target = MOVES[node_id]
    sims.power_cycle(node_id, h.arm)
    h.dirty.add(node_id)  # settle() power-cycles it: the defaults (not stored) come back
    node = h.node(node_id)
    assert node.get((0x2070, 2)) == HYBRID, "the hybrid law is the default"
    if law != HYBRID:
        node.set((0x2070, 2), law)
    result = cdra.bus.move_node(h.arm, node, target, tolerance=0.02, timeout=t.wall(6.0), sync_period=t.wall(0.004))
    assert result.state.name == "OPERATION_ENABLED", node.fault_text()
    truth = sims.truth_after(node_id, sims.truth(node_id)["time_s"] + 0.3)
    true = np.array(truth["joints_rad"])[: len(target)]
    mask = int(node.get((0x2204, 0)))
    conditioning = float(node.get((0x2205, 0)))
    tensions = np.array(truth["tensions_n"])
    name = "hybrid law" if law == HYBRID else "all-position law"
    STATS.add(
        f"{t.name}: {name}, node {node_id} to {target}: true {true.round(4).tolist()}, position "
        f"cables 0x{mask:02x}, conditioning {conditioning:.2f}, tensions {tensions.round(1).tolist()} N"
    )
    assert np.abs(true - np.array(target)).max() < 0.02
    if law == HYBRID:
        assert bin(mask).count("1") == len(target), f"0x{mask:02x}"
        assert 0.3 < conditioning <= 1.0
    else:
        assert mask == (1 << CABLES[node_id]) - 1, f"0x{mask:02x}"
        assert conditioning == 0.0
    assert tensions.min() > 4.5, tensions


def test_a_stiffness_target_raises_the_tensions(clean: Host, sims: Sims) -> None:
    """0x2070 sub 3 over the bus: the shoulder held at its target reports its stiffness (0x220A)
    at the lower level (0x220B = 0x2070 sub 1); with a target 0.1 % above it (a configuration
    object: written with the drives off) the same move raises the level and the plant's least
    tension (docs/control.md, A stiffness target), and the module holds."""
    h, t = clean, clean.transport
    node_id, target = 1, MOVES[1]
    sims.power_cycle(node_id, h.arm)
    h.dirty.add(node_id)
    node = h.node(node_id)

    def hold() -> tuple[float, float, dict]:
        result = cdra.bus.move_node(h.arm, node, target, tolerance=0.02, timeout=t.wall(6.0), sync_period=t.wall(0.004))
        assert result.state.name == "OPERATION_ENABLED", node.fault_text()
        truth = sims.truth_after(node_id, sims.truth(node_id)["time_s"] + 0.5)
        return node.get((0x220A, 0)), node.get((0x220B, 0)), truth

    level = node.get((0x2070, 1))
    stiffness, found, before = hold()
    assert stiffness > 1e5 and found == pytest.approx(level), (stiffness, found, level)
    node.disable()
    wanted = stiffness * 1.001
    node.set((0x2070, 3), wanted)
    now, raised, after = hold()
    STATS.add(
        f"{t.name}: shoulder stiffness target {wanted:.0f} N mm/rad: {stiffness:.0f} at {level:.1f} N -> "
        f"{now:.0f} at {raised:.1f} N; true tensions from {min(before['tensions_n']):.1f} to "
        f"{min(after['tensions_n']):.1f} N"
    )
    assert now >= wanted and raised > level + 5.0, (now, raised)
    assert min(after["tensions_n"]) > min(before["tensions_n"]) + 5.0
    true = np.array(after["joints_rad"])[:3]
    assert np.abs(true - np.array(target)).max() < 0.02
