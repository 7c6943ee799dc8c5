# SPDX-License-Identifier: MIT
"""``python -m dda SUBCOMMAND ...``: the dda command line (``run`` a scene file into a run
folder, ``scene`` to write one of the library's scenes, ``biaxial`` for the paper's biaxial test
and its ensembles), the same code as the ``dda`` executable, so the two give the same run
folders. ``python -m dda --help`` lists the subcommands, ``python -m dda run --help`` the options
of one."""
import sys

from . import _core

if __name__ == "__main__":
    sys.exit(_core.cli_main(sys.argv[1:]))
