"""``python -m fsm_engine``: the same as the ``fsm-engine`` command."""

from .cli import main

raise SystemExit(main())
