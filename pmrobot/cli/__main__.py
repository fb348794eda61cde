import sys

from pmrobot.cli.main import main

sys.exit(main())
