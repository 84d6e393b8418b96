"""The ``secplan`` command line: core sub-commands plus those plugins register."""
