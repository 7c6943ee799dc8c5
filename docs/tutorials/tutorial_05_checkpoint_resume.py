# SPDX-License-Identifier: MIT
"""
Checkpoint and resume
=====================

A checkpoint holds the whole state of a run (blocks, contacts and their memory, the time step,
the penalty, the solver's pattern), framed by its length and a checksum. A run resumed from it
continues bit for bit as if it had never stopped: the state hash after the same steps is equal.
"""
import tempfile
from pathlib import Path

import dda

scene = dda.scenes.stack(5)  # five blocks on a fixed base, static mode (a verification scene)
straight = dda.World(scene)
dda.run(straight, 200)

stopped = dda.World(scene)
dda.run(stopped, 120)
path = Path(tempfile.mkdtemp()) / "checkpoint.bin"
dda.save_checkpoint(stopped, str(path))  # written to a temporary file, fsynced, then renamed
resumed = dda.load_checkpoint(str(path))
dda.run(resumed, 80)
print(f"straight through: step {straight.step_count}, state hash {straight.state_hash():016x}")
print(f"stopped and resumed: step {resumed.step_count}, state hash {resumed.state_hash():016x}")
assert resumed.state_hash() == straight.state_hash()

# %%
# A damaged checkpoint is refused with what is wrong, never half-read:
data = bytearray(path.read_bytes())
data[len(data) // 2] ^= 0xFF
path.write_bytes(bytes(data))
try:
    dda.load_checkpoint(str(path))
except ValueError as e:
    print(e)
