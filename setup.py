"""The wheel's build: the extension module rocklab._rocklab comes from the project's CMake build
(python/CMakeLists.txt), the package's Python files from python/rocklab; the version is the
CMake project's. ROCKLAB_CMAKE_BUILD_DIR names a configured build tree to build _rocklab in
(build/release after `./run build`); without it a Release tree is configured in build/wheel."""
import os
import pathlib
import re
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(rocklab VERSION ([0-9.]+)", text).group(1)


class CMakeBuild(build_ext):
    """Builds _rocklab with CMake and puts it where setuptools packs the extension."""

    def build_extension(self, ext):
        tree = pathlib.Path(os.environ.get("ROCKLAB_CMAKE_BUILD_DIR", ROOT / "build" / "wheel"))
        if not (tree / "CMakeCache.txt").exists():
            subprocess.run(["cmake", "-S", str(ROOT), "-B", str(tree), "-G", "Ninja",
                            "-DCMAKE_BUILD_TYPE=Release", "-DROCKLAB_BUILD_TESTS=OFF",
                            "-DROCKLAB_BUILD_BENCH=OFF", "-DROCKLAB_PYTHON=ON",
                            f"-DPython_EXECUTABLE={sys.executable}"], check=True)
        subprocess.run(["cmake", "--build", str(tree), "--target", "_rocklab"], check=True)
        built = tree / "python" / "rocklab" / ("_rocklab" + sysconfig.get_config_var("EXT_SUFFIX"))
        if not built.is_file():
            raise RuntimeError(f"{built} was not built: the tree {tree} is configured for another "
                               f"Python than {sys.executable} (its Python_EXECUTABLE)")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)
        # The DIC's image and video readers, loaded beside the extension (dic/codecs.hpp).
        shutil.copy2(built.parent / "librocklab_codecs.so", target.parent / "librocklab_codecs.so")


(ROOT / "build" / "setuptools").mkdir(parents=True, exist_ok=True)
setup(version=version(),
      ext_modules=[Extension("rocklab._rocklab", sources=[])],
      cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": str(ROOT / "build" / "setuptools")},
               "egg_info": {"egg_base": str(ROOT / "build" / "setuptools")}})
