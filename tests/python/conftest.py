# The gammarl package under test comes from PYTHONPATH (build/python); the CLI from
# GAMMARL_BINARY (both set by the CTest entry, tests/CMakeLists.txt).
import os

import pytest


@pytest.fixture(scope="session")
def gammarl_binary():
    path = os.environ.get("GAMMARL_BINARY")
    if not path:
        pytest.skip("GAMMARL_BINARY is not set")
    return path


@pytest.fixture(scope="session")
def source_dir():
    return os.environ.get("GAMMARL_SOURCE_DIR",
                          os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
