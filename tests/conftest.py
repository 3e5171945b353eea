import numpy as np
import pytest

import riada


@pytest.fixture(scope="session")
def real():
    return np.dtype(riada._core.real_dtype)


def pytest_collection_modifyitems(config, items):
    """Tests marked `gpu` need the CUDA backend and a device: where there is none they
    are skipped, and the reason says why (riada._core.cuda_unavailable)."""
    why = riada._core.cuda_unavailable()
    if not why:
        return
    skip = pytest.mark.skip(reason=f"gpu: {why}")
    for item in items:
        if "gpu" in item.keywords:
            item.add_marker(skip)
