import pytest

SLOW_QPMP = ("test_six_dof_limited_qpmp_never_breaks_its_constraints", "test_lazy_constraints_equal_the_full_qp",
             "test_qpmp_never_breaks_its_constraints")
"""test_qpmp.py's long property tests, marked here: that file is being rewritten with the QP solver (issue 16)."""


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.path.name == "test_qpmp.py" and item.originalname in SLOW_QPMP:
            item.add_marker(pytest.mark.slow)
