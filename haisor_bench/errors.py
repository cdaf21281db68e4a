"""Typed errors. Library code raises these; only the CLI turns them into exit codes."""


class HaisorError(Exception):
    """Base class of every error the benchmark raises on purpose."""


class InputError(HaisorError):
    """Bad user input (a file, a name, an option). The CLI prints the message as one
    line on stderr and exits with status 2."""


class SceneFormatError(InputError):
    """A scene file that does not follow ``haisor-scene/1``: ``problems`` holds one line per
    problem found (the message joins them)."""

    def __init__(self, *problems: str):
        super().__init__("; ".join(problems))
        self.problems = problems


class AssetError(InputError):
    """A furniture model that cannot be read, or an asset id the library does not have."""
