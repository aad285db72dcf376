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


@pytest.fixture(scope="session")
def example(source_dir):
    """example("python", "own_env"): a module of examples/FOLDER/, imported for its parts."""
    import importlib.util

    def load(folder, name):
        path = os.path.join(source_dir, "examples", folder, f"{name}.py")
        spec = importlib.util.spec_from_file_location(f"gammarl_example_{name}", path)
        module = importlib.util.module_from_spec(spec)
        import sys
        sys.modules[spec.name] = module  # so that pickle finds its classes (checkpoints)
        spec.loader.exec_module(module)
        return module

    return load
