"""Builds gammarl's Python extension with CMake for pip and python3 -m build (pyproject.toml
holds the package's metadata).

The extension is the CMake target _gammarl (python/CMakeLists.txt), built in a CMake build
folder of its own, build/python-package (kept between installs, so a second install rebuilds
only what changed), or in GAMMARL_BUILD_DIR when that names a build folder already
configured (CI installs from the build it has just tested). Tests and benchmarks are not
built. The interpreter that runs pip is the one the extension is built for.
"""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = os.path.dirname(os.path.abspath(__file__))


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("GAMMARL_BUILD_DIR") or os.path.join(SOURCE, "build", "python-package")
        build_dir = os.path.abspath(build_dir)
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            generator = ["-G", "Ninja"] if shutil.which("ninja") else []
            subprocess.check_call(["cmake", "-S", SOURCE, "-B", build_dir, *generator,
                                   "-DCMAKE_BUILD_TYPE=Release", "-DGAMMARL_BUILD_TESTS=OFF",
                                   "-DGAMMARL_BUILD_BENCHMARKS=OFF",
                                   f"-DPython_EXECUTABLE={sys.executable}"])
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        subprocess.check_call(["cmake", "--build", build_dir, "--target", "_gammarl", "-j", jobs])
        built = os.path.join(build_dir, "python", "gammarl")
        names = [f for f in os.listdir(built) if f.startswith("_gammarl") and f.endswith(".so")]
        if len(names) != 1:
            raise RuntimeError(f"expected one _gammarl extension in {built}, found {names}")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        # The name pip expects for this interpreter; the build's was made for the interpreter
        # CMake found, which must be the same version (one ABI tag).
        if names[0] != os.path.basename(target):
            raise RuntimeError(f"{built}/{names[0]} was built for another Python than "
                               f"{sys.executable} (expects {os.path.basename(target)}): "
                               "configure GAMMARL_BUILD_DIR with -DPython_EXECUTABLE")
        shutil.copyfile(os.path.join(built, names[0]), target)


setup(ext_modules=[CMakeExtension("gammarl._gammarl")], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": os.path.join("build", "setuptools")},
               "egg_info": {"egg_base": os.path.join("build")}})
