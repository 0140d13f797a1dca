"""Build of the native particle engine (plugins/load/native/dem_engine.c) against the installed
``mujoco`` wheel's headers and library; everything else is in pyproject.toml."""

import os
from pathlib import Path

from setuptools import Extension, find_packages, setup
from setuptools.command.build_ext import build_ext

NATIVE = "vibro.plugins.load._dem_engine"
SKIP = os.environ.get("VIBRO_NO_NATIVE", "") not in ("", "0")
PORTABLE = os.environ.get("VIBRO_PORTABLE", "") not in ("", "0")  # no -march=native (a wheel for other machines)

NO_COMPILER = """
vibro: the native particle engine (plugins/load/native/dem_engine.c) could not be compiled:
{error}

It needs a C compiler (gcc or clang) and the headers of the `mujoco` package. On Debian or
Ubuntu: `apt-get install build-essential`; on macOS: `xcode-select --install`. Then run the
install again. To install without it (the bulk load then runs on MuJoCo's contacts only,
load.engine=mujoco), set VIBRO_NO_NATIVE=1.
"""


class BuildNative(build_ext):
    """Compile against the mujoco found in the build environment; a clear message without a compiler."""

    def build_extension(self, ext):
        import mujoco

        package = Path(mujoco.__file__).parent
        libraries = sorted(package.glob("libmujoco.so.*")) or sorted(package.glob("libmujoco.*.dylib"))
        ext.include_dirs.append(str(Path(mujoco.HEADERS_DIR).parent))
        if libraries:   # link by the file's own name: the wheel has no unversioned libmujoco.so
            ext.library_dirs.append(str(package))
            ext.extra_link_args.append(f"-l:{libraries[-1].name}")
        ext.define_macros.append(("VIBRO_MUJOCO_VERSION", f'"{mujoco.__version__}"'))
        plain = (list(ext.extra_compile_args), list(ext.extra_link_args))
        # this machine's vector units (the contact law runs over batches of contacts in them;
        # -ffp-contract=off keeps the results bit for bit those of a portable build), then
        # threads within a step (config threads), then neither
        native = [] if PORTABLE else ["-march=native"]
        tries = [(native + ["-fopenmp"], ["-fopenmp"]), (["-fopenmp"], ["-fopenmp"]), ([], [])]
        for flags, links in tries if native else tries[1:]:
            ext.extra_compile_args, ext.extra_link_args = plain[0] + flags, plain[1] + links
            try:
                super().build_extension(ext)
                if not links:
                    print("vibro: the native particle engine was built without OpenMP (one thread)")
                return
            except Exception as error:  # CompileError, LinkError, a missing compiler executable
                failure = error
        raise SystemExit(NO_COMPILER.format(error=failure)) from None


extensions = [] if SKIP else [
    Extension(NATIVE, sources=["plugins/load/native/dem_engine.c"],
              extra_compile_args=["-O3", "-std=c11", "-fno-math-errno", "-fno-trapping-math",
                                  "-ffp-contract=off", "-Wall"]),
]

# every package under vibro/ and plugins/ (the latter installed as vibro.plugins), found, not listed
packages = ["vibro", *(f"vibro.{p}" for p in find_packages("vibro")),
            "vibro.plugins", *(f"vibro.plugins.{p}" for p in find_packages("plugins"))]

setup(packages=packages, ext_modules=extensions, cmdclass={"build_ext": BuildNative})
