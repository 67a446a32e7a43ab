"""`cmake --install --component python` puts the package where the configured Python looks under
the prefix (VIDET_PYTHON_INSTALL_DIR), and it imports from there on its own."""
import os
import pathlib
import subprocess
import sys


def test_the_installed_package_imports(tmp_path):
    build, cmake, install_dir = (os.environ[k] for k in ("VIDET_BUILD_DIR", "VIDET_CMAKE", "VIDET_PYTHON_INSTALL_DIR"))
    prefix = tmp_path / "prefix"
    subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", str(prefix)], check=True,
                   capture_output=True)
    package = prefix / install_dir / "videt"
    assert sorted(p.name for p in package.iterdir() if not p.name.startswith("_videt.cpython")) == [
        "__init__.py", "_videt.pyi", "py.typed"]
    environment = dict(os.environ, PYTHONPATH=str(prefix / install_dir))
    done = subprocess.run([sys.executable, "-c", "import videt; print(videt.__file__); print(videt.StereoMatcher(64, 48).threads > 0)"],
                          env=environment, capture_output=True, text=True, check=True, cwd=tmp_path)
    assert done.stdout.split() == [str(package / "__init__.py"), "True"]
