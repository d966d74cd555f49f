"""``python -m npid_lib``: see :mod:`npid_lib.cli`."""
from .cli import main

raise SystemExit(main())
