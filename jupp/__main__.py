import sys

from jupp.cli import main

sys.exit(main())
