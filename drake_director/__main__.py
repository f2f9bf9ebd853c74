import sys

from drake_director.cli import main

sys.exit(main())
