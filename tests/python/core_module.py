"""The compiled module talus._core for the tests that need it: when this build tree makes it
(TALUS_EXPECT_CORE=1, set by ctest) a missing module fails the test; otherwise (a tree configured without
pybind11, or pytest by hand without the variable) the test is skipped."""
import os

import pytest

import talus


def require_core():
    if talus.core_available():
        return
    if os.environ.get("TALUS_EXPECT_CORE") == "1":
        pytest.fail("talus._core is missing from {} although this tree builds it".format(
            os.path.dirname(talus.__file__)))
    pytest.skip("talus._core is not built (pybind11-dev missing when the tree was configured)")
