#!/usr/bin/env python3
"""Sequence mode of the peers harness (cold, hot, warm): see hqpbench_peers/sequence.py."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from hqpbench_peers.sequence import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
