"""``python -m allanins``: the command line (see ``allanins --help``)."""
import sys

from .cli import main

sys.exit(main())
