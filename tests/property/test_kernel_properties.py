"""Property tests over the real C++ kernels (hypothesis)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from riada._core import testing as T

kernels = st.sampled_from(["wendland_c2", "cubic_spline"])
dims = st.sampled_from([2, 3])


@settings(max_examples=60, deadline=None)
@given(kind=kernels, dim=dims, h=st.floats(1e-3, 10.0))
def test_positive_decreasing_and_scaled(kind, dim, h):
    r = np.linspace(0.0, 2.0 * h, 200, endpoint=False)
    w = T.kernel_w(kind, dim, r, h)
    assert np.all(w > 0)
    assert np.all(np.diff(w) <= 1e-6 * w[0])
    # W(r, h) = h^-dim W(r/h, 1): one shape at every resolution
    w1 = T.kernel_w(kind, dim, r / h, 1.0) / h**dim
    assert np.allclose(w, w1, rtol=1e-4, atol=1e-6 * w1.max())


@settings(max_examples=60, deadline=None)
@given(kind=kernels, dim=dims, h=st.floats(1e-2, 1.0), q=st.floats(0.0, 1.999))
def test_gradient_factor_is_negative_inside(kind, dim, h, q):
    f = T.kernel_f(kind, dim, np.array([q * h]), h)[0]
    assert f < 0 or (q > 1.99 and f <= 0)
