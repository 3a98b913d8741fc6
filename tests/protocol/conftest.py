"""Shared fixtures of the protocol tests: the declarations in protocol/ and the DBC built from them."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from cdra_protocol import gen_dbc, od_model


@pytest.fixture(scope="session")
def bus() -> dict:
    return od_model.load_bus()


@pytest.fixture(scope="session")
def errors() -> dict:
    return od_model.load_errors()


@pytest.fixture(scope="session")
def ods() -> dict[int, Any]:
    return {n: od_model.load_od(n) for n in (1, 2, 3)}


@pytest.fixture(scope="session")
def dbc_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("dbc") / "cdra.dbc"
    assert gen_dbc.main(["--out", str(out)]) == 0
    return out


@pytest.fixture(scope="session")
def dbc(dbc_path: Path) -> Any:
    import cantools

    return cantools.database.load_file(str(dbc_path))
