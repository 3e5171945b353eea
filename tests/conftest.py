import numpy as np
import pytest

import riada


@pytest.fixture(scope="session")
def real():
    return np.dtype(riada._core.real_dtype)
