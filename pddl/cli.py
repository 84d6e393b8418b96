"""CLI registration for the PDDL plugin (being written)."""


def register(subparsers, common) -> None:  # noqa: D103 - filled in by the plugin's author
    return None
