#!/usr/bin/env python3
"""Entry point of the peers harness: see README.md and hqpbench_peers/cli.py."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from hqpbench_peers.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
