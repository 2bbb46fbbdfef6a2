"""``python -m mmlab``: see :mod:`mmlab.cli`."""
import sys

from .cli import main

sys.exit(main())
