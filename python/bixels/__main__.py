"""python -m bixels: the bixels command."""

import sys

from .cli import main

sys.exit(main())
