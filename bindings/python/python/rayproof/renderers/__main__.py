"""python -m rayproof.renderers: see rayproof.renderers.main."""

import sys

from . import main

if __name__ == "__main__":
    sys.exit(main())
