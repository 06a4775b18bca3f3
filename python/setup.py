"""Packages ffr/ with the _core extension that CMake built: from $FFR_BUILD_DIR/python/ffr,
by default the repository's build/ folder (scripts/build.sh). The version is the project's."""

import glob
import os
import re
import shutil

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
BUILD = os.environ.get("FFR_BUILD_DIR", os.path.join(HERE, "..", "build"))


def project_version():
    with open(os.path.join(HERE, "..", "CMakeLists.txt")) as f:
        return re.search(r"project\(ffr VERSION ([0-9.]+)", f.read()).group(1)


class BuildWithExtension(build_py):
    def run(self):
        super().run()
        built = glob.glob(os.path.join(BUILD, "python", "ffr", "_core*.so"))
        if not built:
            raise SystemExit(f"setup.py: no ffr._core in {os.path.join(BUILD, 'python', 'ffr')}: build the project "
                             "first (scripts/build.sh), or set FFR_BUILD_DIR to its build folder")
        target = os.path.join(self.build_lib, "ffr")
        os.makedirs(target, exist_ok=True)
        for path in built:
            shutil.copy2(path, target)


class BinaryDistribution(Distribution):
    """The extension is platform-specific, so the wheel must not claim to be pure Python."""

    def has_ext_modules(self):
        return True


setup(
    version=project_version(),
    packages=["ffr"],
    cmdclass={"build_py": BuildWithExtension},
    distclass=BinaryDistribution,
)
