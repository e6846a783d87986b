"""Compile the native block loop (``python -m rskills.sim.native.build``; ``make venv`` runs it).

Compiles ``block_loop.cc`` against the installed mujoco wheel's headers and ``libmujoco`` into
:func:`rskills.sim.native.library_path` (named by the mujoco version, so that a new mujoco needs a new build). Without
a C++ compiler it says so and exits 0: the controller then runs its Python block loop (the same physics, slower).
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import mujoco

from rskills.sim.native import SOURCE, library_path


def command(output: Path, compiler: str) -> list[str]:
    """The compiler's command line building ``output`` from :data:`SOURCE`."""
    package = Path(mujoco.__file__).resolve().parent
    libraries = sorted(package.glob("libmujoco.so*"))
    if not libraries:
        raise FileNotFoundError(f"no libmujoco.so* in {package}")
    return [*shlex.split(compiler), "-O2", "-std=c++17", "-shared", "-fPIC", "-Wall", "-Werror",
            f"-I{package / 'include'}", str(SOURCE), str(libraries[0]), f"-Wl,-rpath,{package}", "-o", str(output)]


def main() -> int:
    compiler = os.environ.get("CXX", "c++")
    if shutil.which(shlex.split(compiler)[0]) is None:
        print(f"rskills: no C++ compiler ({compiler!r}): the controller runs its Python block loop (same physics, "
              "slower)", file=sys.stderr)
        return 0
    output = library_path()
    cmd = command(output.with_suffix(".tmp"), compiler)
    subprocess.run(cmd, check=True)
    output.with_suffix(".tmp").replace(output)
    print(f"rskills: built {output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
