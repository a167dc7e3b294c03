"""``python -m rapier_rail --version``: the library's version (the package's is the same)."""

import sys

from . import __version__


def main(argv: "list[str]") -> int:
    if argv in (["--version"], ["-V"]):
        print(f"rapier_rail {__version__}")
        return 0
    print("usage: python -m rapier_rail --version", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
