"""``python -m humanoid_srf.cli``: the same as the ``humanoid-srf`` command."""

import sys

from humanoid_srf.cli import main

if __name__ == "__main__":
    sys.exit(main())
