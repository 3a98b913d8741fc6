"""Loads host/cdra/arm_file.py on its own, without importing the cdra package.

The package needs its compiled extension, which the build's header generator
runs before (tools/gen_arm_header.py) and a sim user may not have built
(boards/sim/arm_to_truth.py); arm_file.py is pure Python for them.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

ARM_FILE_PY = Path(__file__).resolve().parent.parent / "host" / "cdra" / "arm_file.py"


def load_arm_file_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("cdra_arm_file", ARM_FILE_PY)
    module = importlib.util.module_from_spec(spec)
    sys.modules["cdra_arm_file"] = module  # dataclasses look the module up
    spec.loader.exec_module(module)
    return module
