"""``python -m kb_agent``: the ``kb-agent`` command."""

import sys

from kb_agent.cli import main

sys.exit(main())
