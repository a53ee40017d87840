"""Errors that the CLI turns into one line: Unavailable with exit status 2, DeviceFailure with 1."""


class Unavailable(Exception):
    """What a case asks for has not landed yet or cannot run here; str(err) names the key."""


class DeviceFailure(Exception):
    """A GPU allocation or kernel launch failed; str(err) says which, on how many particles."""
