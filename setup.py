"""Build of the native particle engine (plugins/load/native/, one concept a file) against the
installed ``mujoco`` wheel's headers and library; everything else is in pyproject.toml.

The engine's settings and state layout are defined once, in plugins/load/engine_schema.py:
before compiling, the build writes the C header ``engine_schema.h`` from it into its temporary
include folder (never committed)."""

import importlib.util
import os
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
NATIVE = "vibro.plugins.load._dem_engine"
NATIVE_DIR = Path("plugins") / "load" / "native"
SCHEMA = Path("plugins") / "load" / "engine_schema.py"
SKIP = os.environ.get("VIBRO_NO_NATIVE", "") not in ("", "0")
PORTABLE = os.environ.get("VIBRO_PORTABLE", "") not in ("", "0")  # no -march=native (a wheel for other machines)

NO_COMPILER = """
vibro: the native particle engine (plugins/load/native/) could not be compiled:
{error}

It needs a C compiler (gcc or clang) and the headers of the `mujoco` package. On Debian or
Ubuntu: `apt-get install build-essential`; on macOS: `xcode-select --install`. Then run the
install again. To install without it (the machines then run, a bulk load does not: its
pour is the engine's), set VIBRO_NO_NATIVE=1.
"""


def write_schema_header(folder: Path) -> Path:
    """engine_schema.h from the schema (read by its file: the package need not be importable
    yet), rewritten only when it changes."""
    spec = importlib.util.spec_from_file_location("vibro_engine_schema", HERE / SCHEMA)
    schema = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = schema   # (its dataclasses look their module up)
    spec.loader.exec_module(schema)
    header = folder / "engine_schema.h"
    text = schema.c_header()
    folder.mkdir(parents=True, exist_ok=True)
    if not header.is_file() or header.read_text(encoding="utf-8") != text:
        header.write_text(text, encoding="utf-8")
    return header


class BuildNative(build_ext):
    """Compile against the mujoco found in the build environment; a clear message without a compiler."""

    def build_extension(self, ext):
        import mujoco

        ext.include_dirs.append(str(write_schema_header(Path(self.build_temp) / "include").parent))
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


def native_files(pattern: str) -> list[str]:
    return sorted(str(path.relative_to(HERE)) for path in (HERE / NATIVE_DIR).glob(pattern))


extensions = [] if SKIP else [
    Extension(NATIVE, sources=native_files("*.c"), depends=native_files("*.h") + [str(SCHEMA)],
              extra_compile_args=["-O3", "-std=c11", "-fno-math-errno", "-fno-trapping-math",
                                  "-ffp-contract=off", "-fvisibility=hidden", "-Wall"]),
]

setup(ext_modules=extensions, cmdclass={"build_ext": BuildNative})
