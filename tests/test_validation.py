"""Every validation case of docs/validation/validate.md within its tolerance (references in vibro/validation.py)."""

from __future__ import annotations

import pytest

from vibro.validation import CASES


@pytest.mark.parametrize("name", list(CASES))
def test_validation_case(name):
    rows = CASES[name]()
    assert rows
    failed = [r for r in rows if not r["ok"]]
    assert not failed, failed
