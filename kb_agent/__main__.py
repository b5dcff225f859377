"""``python -m kb_agent``: the ``kb-agent`` command."""

import sys

from kb_agent.cli import main

if __name__ == "__main__":
    sys.exit(main())
