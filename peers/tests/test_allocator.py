"""The harness's allocator policy (hqpbench_peers/allocator.py)."""
import os
import subprocess
import sys

import pytest

PEERS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, PEERS)

from hqpbench_peers import allocator  # noqa: E402


def policy_in_child(env_value):
    env = dict(os.environ)
    env.pop("HQPBENCH_ALLOCATOR", None)
    if env_value is not None:
        env["HQPBENCH_ALLOCATOR"] = env_value
    code = ("from hqpbench_peers.allocator import hold_freed_memory as h; "
            "a = h(); assert h() == a; bytearray(64 << 20); print(a)")
    out = subprocess.run([sys.executable, "-c", code], cwd=PEERS, env=env,
                         capture_output=True, text=True, check=True)
    return out.stdout.strip(), out.stderr


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")
def test_the_thresholds_are_set_unless_the_environment_says_default():
    assert policy_in_child(None) == (allocator.HELD, "")
    assert policy_in_child("held") == (allocator.HELD, "")
    assert policy_in_child("default") == (allocator.GLIBC_DEFAULT, "")
    policy, warning = policy_in_child("defualt")
    assert policy == allocator.HELD
    assert "HQPBENCH_ALLOCATOR='defualt'" in warning
