"""``python -m npid_lib``: see :mod:`npid_lib.cli`."""
from .cli.main import main

raise SystemExit(main())
