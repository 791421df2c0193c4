"""``python -m stp``: the same as the ``stp`` command."""

from stp.cli import main

raise SystemExit(main())
