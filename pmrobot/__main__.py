"""`python -m pmrobot`: the same as the `pmrobot` command."""

import sys

from pmrobot.cli.main import main

sys.exit(main())
