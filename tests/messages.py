"""Matching a whole error message: ``pytest.raises(..., match=full(msg))``."""

import re


def full(message: str) -> str:
    """A regex that matches exactly ``message`` (so a changed word or value in it fails the test)."""
    return "^" + re.escape(message) + "$"
