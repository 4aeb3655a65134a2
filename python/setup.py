"""Builds the walkcompass extension with CMake (python/CMakeLists.txt) and packages it.

pip install --no-build-isolation ./python

Environment: WALKCOMPASS_BUILD_DIR (CMake build directory, default python/build/cmake),
CMAKE_BUILD_PARALLEL_LEVEL (compile jobs, default 2), CMAKE_CXX_COMPILER_LAUNCHER (e.g. ccache).
"""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = pathlib.Path(os.environ.get("WALKCOMPASS_BUILD_DIR", HERE / "build" / "cmake"))
        build_dir.mkdir(parents=True, exist_ok=True)
        subprocess.run(
            ["cmake", "-S", str(HERE), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
             f"-DPython_EXECUTABLE={sys.executable}"],
            check=True)
        env = dict(os.environ)
        env.setdefault("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "walkcompass_python"],
                       check=True, env=env)
        built = sorted(build_dir.glob("_walkcompass*.so")) + sorted(build_dir.glob("_walkcompass*.pyd"))
        if not built:
            raise RuntimeError(f"walkcompass: no _walkcompass module in {build_dir}")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(ext_modules=[Extension("walkcompass._walkcompass", sources=[])],
      cmdclass={"build_ext": CMakeBuild})
