import sys

from haisor_bench.cli import main

sys.exit(main())
