"""Fixtures for the host tests: the prototype arm and its parsed arm file."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest
import yaml

import cdra
from cdra_arm.arm_file import DEFAULT_ARM

_PROTOTYPE_DOC: dict[str, Any] = yaml.safe_load(Path(DEFAULT_ARM).read_text())


@pytest.fixture(scope="session")
def arm() -> cdra.Arm:
    return cdra.Arm.load()


@pytest.fixture
def prototype_doc() -> dict[str, Any]:
    """A fresh parsed copy of the shipped arm file, to mutate."""
    return copy.deepcopy(_PROTOTYPE_DOC)
