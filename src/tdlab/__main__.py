"""``python -m tdlab``: the command line."""

from tdlab.cli import main

raise SystemExit(main())
