# SPDX-License-Identifier: MIT
"""Errors a user can fix: the CLI prints them as one line and exits 2."""

import re

__all__ = ["UserError", "SpecError", "ConfigError", "InputDataError", "shown_key"]

_PLAIN_KEY = re.compile(r"^[A-Za-z0-9_.\-\[\]]+$")


class UserError(Exception):
    """Bad input from the user (file, option, value); the message is one line (a line break
    that came in with the user's data is shown escaped)."""

    def __init__(self, message: object = "", *args):
        text = str(message)
        if "\n" in text or "\r" in text:
            text = text.replace("\r", "\\r").replace("\n", "\\n")
        super().__init__(text, *args)


def shown_key(key: object) -> str:
    """A key from the user's file as it goes into a message: as is when plain, else quoted
    (an empty key, spaces, control characters, unicode)."""
    text = str(key)
    return text if _PLAIN_KEY.match(text) else repr(text)


class SpecError(UserError):
    """A fuzzy or Hopfield spec that cannot be loaded: ``FILE: FIELD: reason``."""


class ConfigError(UserError):
    """A fixed-point config that cannot be honoured: ``FILE: FIELD: reason``."""


class InputDataError(UserError):
    """Bad data file (CSV, vectors): ``FILE: row R, column C: reason``."""
